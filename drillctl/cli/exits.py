"""The exit codes of every drillctl command (docs/usage.md lists them per command)."""

__all__ = ["EXIT_OK", "EXIT_FAILED", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]

#: everything asked for ran and was written
EXIT_OK = 0
#: a run, sweep point, claim or check failed; the others were still run and written
EXIT_FAILED = 1
#: bad input (a file, an option, an existing result without --force): nothing was run
EXIT_BAD_INPUT = 2
#: interrupted (Ctrl-C: 128 + SIGINT); what was finished is kept, a rerun goes on
EXIT_INTERRUPTED = 130
