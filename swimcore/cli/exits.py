"""How a command's outcome becomes its exit status and its one line on stderr
(docs/design.md, 'Interfaces'): 0 success, 1 a computation that did not succeed, 2 a usage
error, 130 interrupted (Ctrl-C), 141 the reader of stdout went away (`... | head`: the
shell's 128 + SIGPIPE, nothing printed)."""

import contextlib
import os
import sys

from ..common import validate

BROKEN_PIPE = 141


def message(exc, flags):
    """The one-line message of ``exc`` in the command's terms: an ArgumentError names its
    arguments by this command's flags (validate.ArgumentError), one the command does not
    have as 'the built-in NAME'."""
    if isinstance(exc, validate.ArgumentError):
        text = exc.render(lambda a: flags.get(a, a if a == exc.argument else f"the built-in {a}"))
    else:
        text = str(exc)
    return " ".join(text.split()) or type(exc).__name__


def interrupted(exc):
    """Whether a KeyboardInterrupt is behind ``exc`` (numba re-raises it as SystemError)."""
    while exc is not None:
        if isinstance(exc, KeyboardInterrupt):
            return True
        exc = exc.__cause__ or exc.__context__
    return False


def _reader_gone():
    """stdout's reader closed it: point stdout at /dev/null so that Python's own flush at
    exit does not fail again (the Python docs' recipe for SIGPIPE), nothing printed."""
    with contextlib.suppress(OSError, ValueError, AttributeError):  # stdout is no file (in-process)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return BROKEN_PIPE


def run(name, command, args):
    """``command(args)``'s exit status, every failure as one line on stderr headed
    ``name`` (the program and the subcommand)."""
    try:
        code = command(args)
        sys.stdout.flush()  # a closed reader shows here, not at exit
        return code
    except BrokenPipeError:
        return _reader_gone()
    except RuntimeError as exc:  # a computation that did not succeed: exit 1
        if interrupted(exc):
            print(f"{name}: interrupted", file=sys.stderr)
            return 130
        print(f"{name}: {message(exc, args.flags)}", file=sys.stderr)
        return 1
    except (ValueError, OSError, ArithmeticError) as exc:
        print(f"{name}: error: {message(exc, args.flags)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{name}: interrupted", file=sys.stderr)
        return 130
    except SystemError as exc:  # Ctrl-C inside a compiled kernel
        if not interrupted(exc):
            raise
        print(f"{name}: interrupted", file=sys.stderr)
        return 130
