"""Numbers and datagrams exactly as rcssserver writes them.

rcssserver builds every message with a ``std::ostream`` left at its default settings:
precision 6 and no ``fixed``/``scientific`` flag, which libstdc++ implements by calling
``printf("%.*g", 6, x)``. So a double prints like C's ``%g`` (6 significant digits, trailing
zeros and a bare trailing point removed, ``1e+06`` style exponents, ``-0`` for negative zero),
an ``int`` prints its digits, and a ``bool`` (no ``boolalpha``) prints ``0`` or ``1``.
Python's ``'%g'`` operator is the same algorithm (correctly rounded, like glibc), so
:func:`fmt` is a thin, fast dispatch on the value's type. Only NaN differs: glibc prints
``-nan`` when the sign bit is set, which we reproduce.

Every datagram rcssserver sends ends with a NUL byte (:func:`datagram`); clients read into
buffers of :data:`MAX_MESG_SIZE` bytes.
"""

from __future__ import annotations

import math
import numbers
import sys

__all__ = ["MAX_MESG_SIZE", "fmt", "datagram", "decode_datagram"]

#: rcssserver's ``MaxMesg``: the receive buffer size of server and standard clients.
MAX_MESG_SIZE = 8192


def _fmt_float(x: float) -> str:
    if x != x:  # NaN: glibc keeps the sign
        return "-nan" if math.copysign(1.0, x) < 0 else "nan"
    return "%g" % x  # noqa: UP031 - printf %g is the C++ ostream rule, and fastest


def _fmt_int(x: int) -> str:
    return "%d" % x  # noqa: UP031


def _fmt_bool(x: bool) -> str:
    return "1" if x else "0"


# numpy.float64 joins on first sight (see ``_fmt_other``): importing numpy here would cost
# every client process ~0.2 s CPU at start, and only the server formats numpy scalars.
_BY_TYPE = {float: _fmt_float, int: _fmt_int, bool: _fmt_bool}


def fmt(x: float | int | bool) -> str:
    """Format ``x`` as ``std::ostream << x`` with default flags would (see module docstring).

    Accepts Python and numpy scalars: numpy floats go through ``%g`` like doubles, numpy ints
    print as integers, ``numpy.bool_`` as 0/1.
    """
    f = _BY_TYPE.get(type(x))
    if f is not None:
        return f(x)
    return _fmt_other(x)


def _fmt_other(x: object) -> str:
    # A numpy scalar means numpy is imported: no need to import it to recognise one.
    np = sys.modules.get("numpy")
    if np is not None:
        if isinstance(x, np.bool_):
            return "1" if x else "0"
        if type(x) is np.float64:
            _BY_TYPE[np.float64] = _fmt_float
            return _fmt_float(x)  # type: ignore[arg-type]
    if isinstance(x, numbers.Integral):
        return "%d" % int(x)  # noqa: UP031
    if isinstance(x, numbers.Real):
        return _fmt_float(float(x))
    raise TypeError(f"cannot format {type(x).__name__} as a number")


def datagram(text: str) -> bytes:
    """Encode a message for sending: latin-1 bytes plus rcssserver's trailing NUL.

    latin-1 keeps every byte a client sent (we decode with latin-1 too), so echoed team names
    and say messages round-trip unchanged.
    """
    return text.encode("latin-1", errors="replace") + b"\0"


def decode_datagram(data: bytes) -> tuple[str, bool]:
    """Decode a received datagram: the text up to the first NUL, and whether it had one.

    rcssserver treats the buffer as a C string (text after a NUL is ignored) and warns v>=8
    clients with ``(warning message_not_null_terminated)`` when the last byte is not NUL.
    """
    nul_terminated = data.endswith(b"\0")
    cut = data.find(b"\0")
    if cut >= 0:
        data = data[:cut]
    return data.decode("latin-1"), nul_terminated
