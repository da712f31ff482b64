"""The generated loop's inlined calls (campaign.simulator.inline): the same results as the
calls, no name clashes, and a clear refusal of what cannot be written out."""

import numpy as np
import pytest

from campaign.simulator.inline import InlineError, inline_calls
from campaign.simulator.kernel import source

HEADER = "from tests.simulator.inline_cases import {names}\n\n"


def _run(body: str, names: str, **given):
    """``body`` (a function ``f``) with its calls and inlined: both namespaces after f()."""
    text = HEADER.format(names=names) + body
    inlined = inline_calls(text)
    results = []
    for t in (text, inlined):
        ns = {}
        exec(compile(t, "<case>", "exec"), ns)
        copies = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in given.items()}
        results.append((ns["f"](**copies), copies))
    return inlined, results


def test_a_loop_with_the_callers_own_names_gives_the_calls_result():
    body = """
def f(values):
    i = 7
    total = -1.0
    x = 0.5
    y = running_sum(values, x + 1.0)
    return y, i, total, x
"""
    inlined, (called, written) = _run(body, "running_sum", values=np.array([1.0, 2.0, 4.0]))
    assert "# inlined: y = running_sum(values, x + 1.0)" in inlined
    assert "running_sum(" not in inlined.split("# inlined")[1].split("\n", 1)[1]
    # 7 * 1.5 * 3 + sqrt(2); the caller's i, total and x untouched
    assert called[0] == written[0] == (7 * 1.5 * 3 + np.sqrt(2.0), 7, -1.0, 0.5)


def test_an_assigned_parameter_leaves_the_callers_variable_and_arrays_change_in_place():
    body = """
def f(s):
    lo = 0.25
    clamp_in_place(s, lo)
    return lo
"""
    _, ((lo_c, given_c), (lo_i, given_i)) = _run(body, "clamp_in_place",
                                                 s=np.array([0.1, 0.7, 0.3]))
    assert lo_c == lo_i == 0.25
    assert np.array_equal(given_i["s"], [0.5, 0.7, 0.5])
    assert np.array_equal(given_i["s"], given_c["s"])


def test_two_results_and_a_nested_inline_call():
    body = """
def f(s):
    c, d = pair(2.0, 3.0)
    first = outer(s, c)
    return c, d, first
"""
    inlined, ((r_c, s_c), (r_i, s_i)) = _run(body, "pair, outer", s=np.array([1.0, 20.0]))
    assert r_c == r_i == (5.0, 6.0, 10.0)
    assert np.array_equal(s_i["s"], [10.0, 20.0]) and np.array_equal(s_c["s"], s_i["s"])
    assert "clamp_in_place(" not in inlined.split("def f")[1]  # inlined in turn


def test_what_cannot_be_written_out_is_refused_by_name():
    with pytest.raises(InlineError, match=r"inline_cases\.early: a return before the last"):
        inline_calls(HEADER.format(names="early") + "def f(x):\n    y = early(x)\n")
    with pytest.raises(InlineError, match=r"inline_cases\.keyword: only plain positional"):
        inline_calls(HEADER.format(names="keyword") + "def f(x):\n    y = keyword(x, 1)\n")
    with pytest.raises(InlineError, match=r"clamp_in_place: returns nothing"):
        inline_calls(HEADER.format(names="clamp_in_place")
                     + "def f(s):\n    y = clamp_in_place(s, 0.0)\n")


def test_a_call_inside_an_expression_stays_a_call():
    text = HEADER.format(names="pair") + "def f():\n    return pair(1.0, 2.0)[0] + 1.0\n"
    assert inline_calls(text) == text


def test_the_loop_holds_the_column_and_the_turbine_curves_written_out():
    from campaign.model.extensions import REGISTRY
    from campaign.simulator.kernel import _load

    i = [e.key for e in REGISTRY].index("elastic_water_column")
    text = inline_calls(source())
    for call in ("qg = ppoly_eval(q_breaks, q_coefs, gate_h)",
                 "rated = ppoly_eval(pq_breaks, pq_coefs, q_t)",
                 f"head, q_t = x{i}_output(ep{i}, es{i}, qg_eff)",
                 f"q_in = x{i}_advance(ep{i}, es{i}, dt, h_in, qg_eff)"):
        assert f"# inlined: {call}" in text, call
    code = "\n".join(line for line in text.splitlines() if "# inlined" not in line)
    assert f"x{i}_advance(" not in code and f"x{i}_output(" not in code
    # the sub-steps (rare) stay a call
    assert f"q_in = x{i}_advance_sub_steps(ep{i}, es{i}, dt, h_in, qg_eff)" in code
    # and the compiled module is that text
    assert open(_load().__file__).read() == text
