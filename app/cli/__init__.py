"""The ``strokelab`` command line: one module per command family, over the library functions
of :mod:`app.pipeline`, :mod:`sim` and :mod:`vision`.

Every error meant for the user (:class:`common.errors.StrokelabError`) is printed here, as one
line with exit code 2, never a traceback; Ctrl-C and SIGTERM end a command with one line and
exit codes 130 and 143, after the library has removed its temporary files and ended its child
processes (:class:`common.errors.Interrupted`).
"""

from __future__ import annotations

import contextlib
import logging
import signal
import sys
from collections.abc import Iterator

import typer

from common.errors import Interrupted, StrokelabError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  rich_markup_mode=None,  # help texts say "[default: ...]" literally
                  help="strokelab: a physics-based reference swimmer and motion analysis for "
                       "swimming coaches and researchers.")
log = logging.getLogger("strokelab")


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import PackageNotFoundError, version

        try:
            typer.echo(f"strokelab {version('strokelab')}")
        except PackageNotFoundError:  # run from a checkout that was never installed
            typer.echo("strokelab (not installed)")
        raise typer.Exit(0)


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """strokelab: a physics-based reference swimmer and motion analysis for swimming coaches
    and researchers."""


def _register() -> None:
    from app.cli.analyze import analyze
    from app.cli.calibrate import calibrate_app
    from app.cli.demo import demo
    from app.cli.kinematics import kinematics
    from app.cli.render import render
    from app.cli.report import report
    from app.cli.serve import serve
    from app.cli.sweep import optimize, sweep
    from app.cli.swim import float_, model, simulate
    from app.cli.track import track

    app.command()(simulate)
    app.command(name="float")(float_)
    app.command()(model)
    app.add_typer(calibrate_app, name="calibrate")
    app.command()(track)
    app.command()(render)
    app.command()(analyze)
    app.command()(report)
    app.command()(demo)
    app.command()(kinematics)
    app.command()(serve)
    app.command()(sweep)
    app.command()(optimize)


_register()


@contextlib.contextmanager
def signals_as_interrupted(received: list[int] | None = None) -> Iterator[None]:
    """While inside, SIGINT and SIGTERM raise :class:`Interrupted` in the main thread, so that
    either unwinds the same way: temporary files removed, child processes ended. Each signal's
    number is appended to ``received``: a signal that lands inside a C call can come out as
    that library's own error (ctypes turns it into ``ArgumentError: argument 7: Interrupted``),
    and the caller still knows it was asked to stop."""
    def handler(signum, frame):
        if received is not None:
            received.append(signum)
        raise Interrupted(signum)

    old = {}
    try:
        for sig in (signal.SIGINT, signal.SIGTERM):
            old[sig] = signal.signal(sig, handler)
    except ValueError:  # not the main thread: signals are not ours to handle
        pass
    try:
        yield
    finally:
        for sig, h in old.items():
            signal.signal(sig, h)


def _dispatch(argv: list[str] | None, received: list[int]) -> int:
    """Run one command; every error meant for the user becomes one line and exit code 2, unless
    a signal came first (then the error is the signal's doing: :func:`main` reports that)."""
    try:
        rc = app(args=argv, standalone_mode=False)
        if isinstance(rc, int) and rc:  # a command's typer.Exit(code), returned, not raised
            return rc
    except (StrokelabError, FileNotFoundError) as e:
        if received:
            raise
        typer.echo(f"strokelab: error: {e}", err=True)
        return 2
    except typer.Exit as e:
        return e.exit_code
    except typer.Abort as e:  # typer's answer to an EOFError: input ended unexpectedly
        typer.echo(f"strokelab: error: the input ended unexpectedly ({e.__cause__!r})",
                   err=True)
        return 2
    except typer.TyperException as e:  # usage errors: bad option values, unknown commands
        show = getattr(e, "show", None)
        if show is None:
            raise
        show()
        return int(getattr(e, "exit_code", 2))
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 2 bad input, 130 interrupted, 143 terminated).

    A run that received SIGINT or SIGTERM ends with 128 + signal whatever the signal turned into
    on its way up (an :class:`Interrupted`, or a C library's error wrapping it)."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    received: list[int] = []
    try:
        with signals_as_interrupted(received):
            rc = _dispatch(argv, received)
    except BaseException:
        if not received:
            raise
    if received:
        signum = received[0]
        typer.echo(f"strokelab: {'terminated' if signum == signal.SIGTERM else 'interrupted'}",
                   err=True)
        return 128 + signum
    return rc


def run() -> None:
    """Console-script entry point."""
    sys.exit(main())
