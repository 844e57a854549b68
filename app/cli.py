"""Command line: ``python -m app serve`` (the app), ``demo`` (a printed decomposition)."""

from __future__ import annotations

import argparse
import os
import socket
import sys
import threading
import webbrowser

#: the largest websocket frame the server reads (bytes): larger ones are refused by uvicorn with close
#: code 1009 before they are buffered (the lab's own limit, 64 KB, answers with a message below it)
WS_MAX_BYTES = 1 << 17


def machine_names() -> list[str]:
    """This machine's host names and addresses, the names students may reach a wildcard bind under."""
    names = {socket.gethostname(), socket.getfqdn()}
    try:
        names.update(socket.gethostbyname_ex(socket.gethostname())[2])
    except OSError:
        pass
    return sorted(n for n in names if n)


def course_hosts(args: argparse.Namespace) -> list[str]:
    """The Host names the server answers to besides loopback: ``--allowed-host``, ROBODYN_ALLOWED_HOSTS
    (comma-separated) and, for a wildcard bind, this machine's own names."""
    hosts = list(args.allowed_host or [])
    hosts += [h.strip() for h in os.environ.get("ROBODYN_ALLOWED_HOSTS", "").split(",") if h.strip()]
    if args.host in ("0.0.0.0", "::"):
        hosts += machine_names()
    return hosts


def uvicorn_options(args: argparse.Namespace) -> dict:
    """uvicorn.run's options: the websocket frame limit is enforced by the server, before buffering."""
    return {
        "host": args.host,
        "port": args.port,
        "log_level": args.log_level,
        "ws": "websockets-sansio",
        "ws_max_size": WS_MAX_BYTES,
    }


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from app.api import create_app
    from app.api.settings import Settings
    from app.api.store import default_data_dir

    data = args.data or str(default_data_dir())
    settings = Settings(
        host=args.host,
        port=args.port,
        viewer=not args.no_viewer,
        data_dir=data,
        course=True if args.course else None,
        allowed_hosts=course_hosts(args),
    )
    app = create_app(settings)
    url = f"http://{'127.0.0.1' if args.host in ('0.0.0.0', '::') else args.host}:{args.port}/"
    print(
        f"RoboDyn Lab: open {url}  (Ctrl+C stops); user robots in {app.state.registry.store.dir}", flush=True
    )
    access = app.state.access
    if access.course:
        names = [h for h in settings.allowed_hosts if "." in h or ":" in h] or [args.host]
        base = f"http://{names[0]}:{args.port}"
        print(
            f"Course mode: students need the course key.\n  course key:   {access.course_key}\n"
            f"  join link:    {base}/join?key={access.course_key}\n"
            f"  lecturer key: {access.lecturer_key}  (adds robots to the shared library; keep it private)\n"
            f"  host names:   {', '.join(settings.allowed_hosts) or '(loopback only)'}",
            flush=True,
        )
    if args.open:
        threading.Timer(1.5, webbrowser.open, args=(url,)).start()
    uvicorn.run(app, **uvicorn_options(args))
    return 0


def _demo(args: argparse.Namespace) -> int:
    import numpy as np

    from app.dynamics.decomposition import decompose
    from app.dynamics.library import builtin_robot

    robot = builtin_robot(args.robot)
    n = robot.dof
    q = np.full(n, 0.3)
    qd = np.full(n, 0.5)
    qdd = np.full(n, 1.0)
    d = decompose(robot, q, qd, qdd)
    print(f"{robot.name}: q = {q}, q̇ = {qd}, q̈ = {qdd}")
    for k in ("inertial", "coriolis", "gravity", "friction", "tau"):
        print(f"  {k:9s} {np.array2string(getattr(d, k), precision=4)}")
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["check"]:  # python -m app check <exercise> <file.py> [options]: app/check/
        from app.check import main as check_main

        return check_main(argv[1:])
    parser = argparse.ArgumentParser(prog="robodyn", description="RoboDyn Lab")
    sub = parser.add_subparsers(dest="cmd")
    s = sub.add_parser("serve", help="start the web app")
    s.add_argument("--host", default="127.0.0.1", help="interface to bind (default 127.0.0.1)")
    s.add_argument("--port", type=int, default=8000)
    s.add_argument("--open", action="store_true", help="open a browser")
    s.add_argument("--no-viewer", action="store_true", help="do not start the 3D viewer")
    s.add_argument("--log-level", default="warning")
    s.add_argument(
        "--course",
        action="store_true",
        help="course mode (course key needed) also on loopback, e.g. behind a proxy; on by default when "
        "--host is beyond loopback. Keys: ROBODYN_COURSE_KEY, ROBODYN_LECTURER_KEY (else generated)",
    )
    s.add_argument(
        "--allowed-host",
        action="append",
        metavar="NAME",
        help="a host name students use to reach the server (repeatable; also ROBODYN_ALLOWED_HOSTS)",
    )
    s.add_argument(
        "--data",
        metavar="DIR",
        help="folder where user robots are kept (SQLite + their meshes; default $XDG_DATA_HOME/robodyn-lab "
        "or ~/.local/share/robodyn-lab)",
    )
    sub.add_parser("check", help="check a programming exercise: check <exercise> <file.py>")
    d = sub.add_parser("demo", help="print the torque decomposition for a robot")
    d.add_argument("robot", nargs="?", default="lecture-2link")
    args = parser.parse_args(argv)
    if args.cmd == "serve":
        return _serve(args)
    if args.cmd == "demo":
        return _demo(args)
    parser.print_help()
    return 2


if __name__ == "__main__":
    sys.exit(main())
