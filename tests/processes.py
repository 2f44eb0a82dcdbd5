"""Helpers for tests that start a workflow process and interrupt it."""

import signal


def default_sigint() -> None:
    """``preexec_fn`` that gives the child SIGINT's default action, as a terminal does.

    A test suite run as a background job of a script (``pytest &``) inherits SIGINT
    ignored, and an ignored signal stays ignored across exec: the child would then never see
    the Ctrl-C that the test sends.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)
