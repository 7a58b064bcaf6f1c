"""Values with errors in the tables: the error to two figures, the value to the same place."""

import math

from granular_wet.formatting import value_with_error


def test_value_and_error_share_their_last_decimal():
    assert value_with_error(0.5497, 0.00091) == "0.54970 ± 0.00091"
    assert value_with_error(1.23456, 0.0123) == "1.235 ± 0.012"
    assert value_with_error(-0.006, 0.013) == "-0.006 ± 0.013"
    assert value_with_error(2.5, 0.0995) == "2.50 ± 0.10"         # the error rounds up a figure
    assert value_with_error(1234.5, 31) == "1234 ± 31"
    assert value_with_error(1234.5, 310) == "1230 ± 310"
    assert value_with_error(-0.0001, 0.05) == "0.000 ± 0.050"        # (no "-0")


def test_without_an_error_the_value_alone():
    assert value_with_error(0.123456, None) == "0.1235"
    assert value_with_error(0.123456, math.nan) == "0.1235"
    assert value_with_error(0.123456, 0.0) == "0.1235"
    assert value_with_error(math.nan, 0.1) == "–" and value_with_error(None, 0.1) == "–"
