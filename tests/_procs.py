"""Child processes for the signal tests."""

import signal


def default_sigint() -> None:
    """``preexec_fn`` for a child that must see Ctrl-C as a user's terminal sends it.

    POSIX shells start background jobs (``make test &``, a CI runner's non-interactive
    shell) with SIGINT ignored, children inherit an ignored signal across ``exec``, and
    Python then keeps it ignored instead of raising KeyboardInterrupt.  The signal tests
    model a user's Ctrl-C, so the child starts with the default disposition whatever the
    test runner inherited.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)
