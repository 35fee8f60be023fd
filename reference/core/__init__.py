"""What every program shares: input fields, the one error type, TOML reading, the
report's number formats, the result protocol and the method registry.

Every part (side impact, springs, frames, the open sandbox) takes these from here;
no part imports another part's deck or printout for them.
"""

from reference.core.errors import DeckError, InputError
from reference.core.fields import MAX_TEXT, Field, num, shown, spelled_nonfinite, text_value, to_number
from reference.core.formats import basic_fixed, basic_number
from reference.core.toml import parse_toml

__all__ = ["MAX_TEXT", "DeckError", "Field", "InputError", "basic_fixed", "basic_number", "num", "parse_toml", "shown",
           "spelled_nonfinite", "text_value", "to_number"]
