"""The exceptions of rfm: one class per kind of the library's errors.

Every error rfm raises is an :class:`Error` with the parts of its location
the library knows (``file``, ``line``, ``key``) and its ``kind``, so that a
script can tell "not an RPC file" (:class:`NotAModelError`) from "a broken
RPC file" (:class:`InvalidContentError`) without reading the message::

    try:
        model = rfm.read(path)
    except rfm.NotAModelError:
        pass                      # some other file: skip it
    except rfm.InvalidContentError as e:
        print(f"{e.file}: broken at {e.key or e.line}: {e.message}")
"""

from __future__ import annotations


class Error(Exception):
    """An error of the rfm library.

    Attributes: ``kind`` ("usage", "not-a-model", "invalid-content",
    "unsupported", "io", "numerical"), ``file`` (path, or ""), ``line``
    (1-based, 0 when unknown), ``key`` (key, element, column or option field,
    or ""), ``message`` (the text without the location). ``str(e)`` is the
    full text, as the CLI prints it.
    """

    kind = ""

    def __init__(self, text: str, kind: str = "", file: str = "", line: int = 0,
                 key: str = "", message: str = ""):
        super().__init__(text)
        self.kind = kind or type(self).kind
        self.file = file
        self.line = line
        self.key = key
        self.message = message or text


class UsageError(Error, ValueError):
    """Contradictory or missing options, or an option value the library refuses."""
    kind = "usage"


class NotAModelError(Error):
    """The file is in no format rfm reads for this purpose (skip it)."""
    kind = "not-a-model"


class InvalidContentError(Error, ValueError):
    """A format rfm knows, with content that breaks its rules (a broken file)."""
    kind = "invalid-content"


#: The issue's name for :class:`InvalidContentError`.
InvalidInputError = InvalidContentError


class UnsupportedError(Error):
    """Valid input that rfm does not handle, e.g. a model a format cannot hold."""
    kind = "unsupported"


class IoError(Error, OSError):
    """A file cannot be opened, read, written or renamed (or exists: ``overwrite``)."""
    kind = "io"


class NumericalError(Error, ArithmeticError):
    """The computation cannot deliver (singular system, no convergence)."""
    kind = "numerical"


_BY_KIND = {cls.kind: cls for cls in (UsageError, NotAModelError, InvalidContentError,
                                      UnsupportedError, IoError, NumericalError)}


def error_class(kind: str) -> type:
    """The exception class of a library error kind (used by the native module)."""
    return _BY_KIND.get(kind, Error)
