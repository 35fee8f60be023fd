"""Reading TOML: one parser for every deck, network, frame and scene."""

from __future__ import annotations

import tomllib

from reference.core.errors import InputError


def parse_toml(text: str, source: str = "deck") -> dict:
    """TOML text as a dict; InputError (one line) if it is not valid TOML, holds no key at all
    (an empty file: every program refuses it rather than run its defaults without a word), or
    holds what the parser cannot take (an integer of more than 4300 digits, arrays nested
    thousands deep).

    >>> parse_toml("stop_time = 0.2")
    {'stop_time': 0.2}
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{source}: not valid TOML: {exc}") from None
    except ValueError as exc:
        raise InputError(f"{source}: a number is too large to read ({str(exc).split(':')[0]})") from None
    except RecursionError:
        raise InputError(f"{source}: arrays or tables nested too deep to read") from None
    if not data:
        raise InputError(f"{source}: holds no key (an empty file, or comments only); an empty input is "
                         "refused, not run on defaults")
    return data
