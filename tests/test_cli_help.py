"""Every subcommand's --help ends with an example that the parser accepts,
and every option says what it does."""

from __future__ import annotations

import argparse
import shlex

import pytest

from sabotsep import cli

PARSER = cli.build_parser()
SUBCOMMANDS = next(a for a in PARSER._actions if isinstance(a, argparse._SubParsersAction))


def test_every_subcommand_has_an_example():
    assert set(SUBCOMMANDS.choices) == set(cli.EXAMPLES)


@pytest.mark.parametrize("name", sorted(cli.EXAMPLES))
def test_the_example_is_shown_and_parses(name):
    sub = SUBCOMMANDS.choices[name]
    assert cli.EXAMPLES[name] in sub.format_help()
    argv = shlex.split(cli.EXAMPLES[name].split(">")[0])
    assert argv[:2] == ["sabotsep", name]
    assert PARSER.parse_args(argv[1:]).command == name


@pytest.mark.parametrize("name", sorted(cli.EXAMPLES))
def test_every_option_has_help_text(name):
    def undocumented(parser: argparse.ArgumentParser) -> list[str]:
        missing = []
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                missing += [a for p in action.choices.values() for a in undocumented(p)]
            if not action.help and not isinstance(action, argparse._HelpAction):
                missing.append(action.dest)
        return missing

    assert undocumented(SUBCOMMANDS.choices[name]) == []


def test_a_reader_that_leaves_early_gets_no_traceback():
    import subprocess
    import sys

    command = [sys.executable, "-m", "sabotsep", "schema"]
    with subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
        assert proc.stdout is not None and proc.stderr is not None
        proc.stdout.close()  # the reader leaves before the schema is written, as `| head` may
        err = proc.stderr.read().decode()
    assert "Traceback" not in err, err
