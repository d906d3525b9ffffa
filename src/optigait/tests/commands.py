"""The command line in this process: the same code as ``python -m optigait`` without a new
interpreter per call (test_cli runs the installed entry point end to end)."""

import subprocess


def in_process(capsys, *args) -> subprocess.CompletedProcess:
    """``optigait ARGS`` through ``cli.main``; its exit status and captured output."""
    from optigait.cli import main

    capsys.readouterr()  # what earlier calls printed is not this call's
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return subprocess.CompletedProcess(["optigait", *args], code, out.out, out.err)
