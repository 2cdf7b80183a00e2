"""``pushgrasp`` command line: the parser from each command group's ``register``, and the exit statuses.

JSON goes to stdout (or a file), progress and errors to stderr; bad input
exits with status 2 and a message naming the problem.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys

from pushgrasp_ros.cli import bench_cmds, cache_cmds, capture_cmds, plan_cmds, robot_cmds, ros_cmds
from pushgrasp_ros.cli.args import UsageError
from pushgrasp_ros.cli.help import document

GROUPS = (capture_cmds, cache_cmds, robot_cmds, plan_cmds, ros_cmds, bench_cmds)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="pushgrasp", description="Push-grasp planning for a Barrett WAM + BarrettHand or a Franka Panda (Dogar & Srinivasa 2010).")
    ap.add_argument("-v", "--verbose", action="store_true")
    sub = ap.add_subparsers(dest="command", required=True)
    for group in GROUPS:
        group.register(sub)
    document(ap)
    return ap


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        return args.func(args)
    except UsageError as exc:
        print(f"pushgrasp {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # stdout closed early (`pushgrasp urdf | head`): not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # a path the user gave that cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"pushgrasp {args.command}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
