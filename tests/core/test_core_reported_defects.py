"""Defects found while auditing the thesis (issue 11's errata audit): each
was silently wrong or a foreign traceback."""

import pytest

import lineargraph as lg


@pytest.mark.parametrize("text, why", [
    ("10\u22126", r"character '\u2212' \(U\+2212\) in '10\u22126' is not allowed in a quantity "
                  r"\(write '-' for the minus sign\)"),
    ("10 6", r"two numbers side by side in '10 6' \(pint would multiply them\)"),
    ("1.5 2 kg", r"two numbers side by side in '1.5 2 kg'"),
    ("2\u00d73 kg", r"character '\u00d7' \(U\+00D7\)"),
])
def test_a_value_pint_would_misread_is_refused_naming_the_element(text, why):
    # the thesis' parameters.m writes 10^-6 as "10-6" with a typographic minus: pint read
    # it as 10*6 = 60 (and "10 6" too), a silently wrong mass
    s = lg.System(); s.mass("m", "v", value=1.0)
    with pytest.raises(lg.UnitError, match=rf"^element 'm': value: {why}"):
        s.set_values(m=text)
    assert s.values["m"] == 1.0
    with pytest.raises(lg.UnitError, match="element 'm2'"):
        s.mass("m2", "v", value=text)


@pytest.mark.parametrize("text, si", [("10e-6", 1e-5), ("2 g", 0.002), ("3.5 kg", 3.5),
                                      ("1.5e3 g", 1.5)])
def test_ordinary_quantities_still_read(text, si):
    s = lg.System(); s.mass("m", "v", value=text)
    assert s.values["m"] == pytest.approx(si, rel=1e-15)


def test_the_numeric_path_names_what_it_needs():
    import lineargraph.models.eversion_velocity_control as ch6

    loop = ch6.thesis_loop()
    with pytest.raises(lg.ArgumentError, match=r"numeric_state_space\(\) reads the graph of a "
                                               r"System, got ControlledSystem"):
        lg.numeric_state_space(loop)
    with pytest.raises(lg.ArgumentError, match="got StateModel"):
        lg.numeric_state_space(lg.load_model("rlc_series").state_model())


def test_a_parameter_set_is_a_name():
    with pytest.raises(lg.ArgumentError, match=r"parameter_set must be the name of a parameter "
                                               r"set \(a str\), got dict"):
        lg.load_model("dc_motor_rack_pinion", parameter_set={"R": 1.0})
