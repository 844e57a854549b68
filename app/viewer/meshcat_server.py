"""meshcat's server (ZMQ bridge + web server), bound to the loopback interface only.

meshcat 0.3.2's :class:`~meshcat.servers.zmqserver.ZMQWebSocketBridge` binds its ZMQ socket to
``tcp://127.0.0.1`` but starts its web server with ``app.listen(port)``, i.e. on *every* interface
(ARCHITECTURE, known pitfalls). Here the tornado application is one whose ``listen`` always passes
``address="127.0.0.1"``, so that nothing of the notebook view is reachable from another machine.

Run as ``python -m app.viewer.meshcat_server`` (what :func:`app.viewer.meshcat_view.start_server`
does); it prints ``zmq_url=…`` and ``web_url=…`` as meshcat's own server does, then serves until killed.
Imports meshcat's server (tornado, pyzmq) only.
"""

from __future__ import annotations

import sys

import tornado.web
from meshcat.servers import zmqserver

HOST = "127.0.0.1"


class LoopbackApplication(tornado.web.Application):
    """A tornado application that listens on 127.0.0.1 whatever its caller asks for."""

    def listen(self, port, address=None, **kwargs):
        return super().listen(port, address=HOST, **kwargs)


class LoopbackBridge(zmqserver.ZMQWebSocketBridge):
    """meshcat's bridge with the web server (static viewer files + websocket) on 127.0.0.1 only."""

    def __init__(self, zmq_url: str | None = None, port: int | None = None):
        super().__init__(zmq_url=zmq_url, host=HOST, port=port)

    def make_app(self):
        return LoopbackApplication(
            [
                (
                    r"/static/(.*)",
                    zmqserver.StaticFileHandlerNoCache,
                    {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML},
                ),
                (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
            ]
        )


def _exit_with(parent: int) -> None:
    """End this server once ``parent`` (the Python that started it: a script, a Jupyter kernel) is gone,
    also when it was killed and had no chance to stop its children."""
    import os
    import threading
    import time

    def watch():
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)

    threading.Thread(target=watch, daemon=True).start()


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description="meshcat's server, on 127.0.0.1 only")
    parser.add_argument("--zmq-url", default=None, help="tcp://127.0.0.1:PORT (default: a free port ≥ 6000)")
    parser.add_argument("--port", type=int, default=None, help="web port (default: a free port ≥ 7000)")
    parser.add_argument("--parent", type=int, default=None, help="exit when this process has ended")
    args = parser.parse_args(argv)
    if args.parent:
        _exit_with(args.parent)
    if args.zmq_url and not args.zmq_url.startswith(f"tcp://{HOST}:"):
        print(f"the ZMQ socket must be on {HOST}", file=sys.stderr)
        return 2
    bridge = LoopbackBridge(zmq_url=args.zmq_url, port=args.port)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
