"""Numbers as the tables print them: a value with its error, both to the error's precision."""

import math


def value_with_error(value, error, digits=4):
    """``"v ± e"`` with the error to two significant figures and the value rounded to the same
    decimal place (0.5497 ± 0.00091 -> ``0.54970 ± 0.00091``). Without a finite positive error,
    the value alone to `digits` significant figures; a missing or non-finite value is ``–``."""
    if value is None or not math.isfinite(value):
        return "–"
    value = value + 0.0    # no "-0"
    if error is None or not math.isfinite(error) or error <= 0:
        return f"{value:.{digits}g}"
    place = 1 - math.floor(math.log10(error))     # decimals that keep two figures of the error
    error = round(error, place)
    if error >= 10.0 ** (2 - place):              # rounding up to a third figure (0.0995 -> 0.10)
        place -= 1
        error = round(error, place)
    value = round(value, place) + 0.0
    if place > 0:
        return f"{value:.{place}f} ± {error:.{place}f}"
    return f"{value:.0f} ± {error:.0f}"
