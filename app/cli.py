"""Command line: ``python -m app serve`` (the app), ``demo`` (a printed decomposition)."""

from __future__ import annotations

import argparse
import sys
import threading
import webbrowser


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from app.api import create_app
    from app.api.settings import Settings
    from app.api.store import default_data_dir

    data = args.data or str(default_data_dir())
    settings = Settings(host=args.host, port=args.port, viewer=not args.no_viewer, data_dir=data)
    app = create_app(settings)
    url = f"http://{'127.0.0.1' if args.host in ('0.0.0.0', '::') else args.host}:{args.port}/"
    print(
        f"RoboDyn Lab: open {url}  (Ctrl+C stops); user robots in {app.state.registry.store.dir}", flush=True
    )
    if args.open:
        threading.Timer(1.5, webbrowser.open, args=(url,)).start()
    uvicorn.run(app, host=args.host, port=args.port, log_level=args.log_level, ws="websockets-sansio")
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
