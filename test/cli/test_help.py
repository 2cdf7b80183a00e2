"""Every subcommand's --help describes each option and shows its default."""

import argparse

from pushgrasp_ros.cli.main import build_parser


def _subparsers(parser, prefix=()):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield (*prefix, name), sub
                yield from _subparsers(sub, (*prefix, name))


def test_every_option_has_help_with_its_default():
    missing = []
    for path, sub in _subparsers(build_parser()):
        for action in sub._actions:
            if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
                continue
            name = "/".join(action.option_strings) or action.dest
            where = " ".join(path) + " " + name
            if not action.help or action.help == argparse.SUPPRESS:
                missing.append(f"{where}: no help")
                continue
            if action.option_strings and not any(action.default is v for v in (None, False, argparse.SUPPRESS)) and "default" not in action.help:
                missing.append(f"{where}: default {action.default!r} not shown")
    assert not missing, "\n".join(missing)


def test_help_renders_for_every_subcommand():
    for path, sub in _subparsers(build_parser()):
        text = sub.format_help()
        assert "usage: pushgrasp " + " ".join(path) in text
