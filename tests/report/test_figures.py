"""The figures' house style and the URL fetcher's refusals."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from campaign.report import characteristic_plots as K
from campaign.report import comparison_plots as C
from campaign.report import diagrams
from campaign.report import figures as F
from campaign.report.render import LocalFetcher


def labels(fig):
    return [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes if ax.axison]


def test_thin_keeps_every_extreme():
    t = np.arange(200_000) / 100.0
    y = np.sin(t)
    y[123_457] = 7.0
    y[5] = -3.0
    tt, yy = F.thin(t, y, 1000)
    assert tt.size <= 1000 and np.all(np.diff(tt) > 0)
    assert yy.max() == 7.0 and yy.min() == -3.0


@pytest.mark.parametrize("make", [
    lambda s: F.time_plot([s], "Frequency deviation [pu]", start_s=1.0),
    lambda s: F.power_with_water_hammer([s], 1.0, {"depth_pu": -0.02, "time_to_extreme_s": 0.5,
                                                   "duration_s": 1.0}),
    lambda s: F.stacked_time_plot([([s], "Stroke [pu]"), ([s], "Power [pu]")], start_s=1.0,
                                  marks=[(1.2, "gate moves")]),
])
def test_time_axes_carry_units(make):
    t = np.linspace(0, 20, 2001)
    fig = make(F.Series("x", t, np.tanh(t - 1)))
    for _xlabel, ylabel in labels(fig):
        assert ylabel == "" or ("[" in ylabel and ylabel.endswith("]"))
    assert any(x == "Time [s]" for x, _ in labels(fig))


def test_bode_axes():
    f = np.geomspace(0.01, 5, 50)
    c = C.BodeCurve("gate", f, 1 / (1 + f), -np.degrees(np.arctan(f)), np.where(f > 3, 0.5, 1.0))
    fig = C.bode([c], resonance_hz=1.3)
    (g_x, g_y), (p_x, p_y) = labels(fig)
    assert g_y.startswith("Gain [dB") and p_y == "Phase [deg]" and p_x == "Frequency [Hz]"
    assert fig.axes[0].get_xscale() == "log"


def test_diagrams_draw():
    for fig in (diagrams.turbine_diagram(1.5, 0.033, 0.0, 0.0),
                diagrams.governor_diagram(2, 0.4, 0.3, 0.2, 0.05, "power", 0.02, 0, 0, 1, 0.1),
                diagrams.governor_diagram(2, 0.4, 0.3, 0.2, 0.05, "gate", 0.02, 0, 0, 1, 0.1,
                                          derivative_frequency_share=1.0),
                diagrams.governor_diagram(2, 0.4, 0.3, 0.2, 0.05, "power", 0.02, 0, 0, 1, 0.1,
                                          derivative_frequency_share=0.4),
                diagrams.turbine_diagram(1.5, 0.033, 0.0, 0.0, head_exponent=1.4),
                diagrams.servo_diagram(8, 0.05, 0.1, 0.125, 0, 1, True, 0.2, 0.002)):
        texts = [t.get_text() for t in fig.axes[0].texts]
        assert len(texts) > 5


def test_the_turbine_diagram_draws_the_head_and_conduit_extensions_of_the_plan():
    from campaign.model.extensions import BY_KEY
    from campaign.plan import load_plan
    from campaign.report.chapters.governor import diagram_blocks

    plan = load_plan(Path(__file__).resolve().parents[2] / "plans" / "example.yaml")
    keys = ("surge_tank", "tailwater_rise", "elastic_water_column")
    on = plan.model_copy(update={"extensions": plan.extensions.model_copy(
        update={k: BY_KEY[k].on for k in keys})})
    head, conduit = diagram_blocks(on, "head"), diagram_blocks(on, "conduit")
    assert len(head) == 2 and len(conduit) == 1
    fig = diagrams.turbine_diagram(1.5, 0.033, 0.0, 0.0, head_blocks=head,
                                   conduit_blocks=conduit)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert all(b in texts for b in head + conduit)
    assert not any(t.startswith("1 / (Tw·s)") for t in texts)  # the elastic column replaces it
    assert "h_gross" in texts
    plain = [t.get_text() for t in diagrams.turbine_diagram(1.5, 0.033, 0.0, 0.0).axes[0].texts]
    assert "h_gross" not in plain and "1 / (Tw·s)\nTw = 1.50 s" in plain


def test_governor_diagram_draws_where_the_derivative_acts():
    def texts(**kw):
        fig = diagrams.governor_diagram(2, 0.4, 0.3, 0.2, 0.05, "gate", 0.02, 0, 0, 1, 0.1, **kw)
        return " ".join(t.get_text() for t in fig.axes[0].texts)

    assert "Kp + Ki/s + Kd·s/(1 + Td·s)" in texts()
    on_f = texts(derivative_frequency_share=1.0)
    assert "Kp + Ki/s\n" in on_f and "on −(Δf + ΔF0)\n" in on_f
    assert "0.6 × droop" in texts(derivative_frequency_share=0.4)


def test_fetcher_refuses_remote_and_outside_files(tmp_path):
    inside = tmp_path / "run" / "a.svg"
    inside.parent.mkdir()
    inside.write_text("<svg/>")
    outside = tmp_path / "b.svg"
    outside.write_text("<svg/>")
    f = LocalFetcher([tmp_path / "run"])
    assert f.fetch(inside.as_uri()).read() == b"<svg/>"
    for url in ("http://example.com/a.png", "https://example.com/a.png", outside.as_uri(),
                (tmp_path / "run" / ".." / "b.svg").as_uri(), "data:image/png;base64,AAAA"):
        with pytest.raises(ValueError, match="refused"):
            f.fetch(url)
    assert len(f.refused) == 5


# ------------------------------------------------------------------- units, colours, files

EXAMPLE = Path(__file__).resolve().parents[2] / "plans" / "example.yaml"


@pytest.fixture(scope="module")
def unit():
    from campaign.plan import load_plan

    return load_plan(EXAMPLE).unit


def test_axes_are_in_engineering_units_with_pu_on_the_right(unit):
    from campaign.report.chapters.figure_list import axis_of

    power = axis_of("TU_pelec", unit)
    assert power.label == "Power [MW]" and power.per_pu == unit.rated_turbine_power_mw
    small = axis_of("freq_dev", unit, np.array([0.0, -0.001]))
    assert small.label == "Frequency deviation [mHz]"
    assert small.per_pu == pytest.approx(1000 * unit.rated_frequency_hz)
    big = axis_of("freq_dev", unit, np.array([0.0, -0.02]))  # 1.2 Hz at 60 Hz
    assert big.label == "Frequency deviation [Hz]" and big.per_pu == unit.rated_frequency_hz
    gate = axis_of("gate", unit, change=True, quantity="Gate stroke")
    assert gate.label == "Gate stroke change [%]" and gate.per_pu == 100.0
    assert axis_of("head", unit).label == "Head [m]"

    t = np.linspace(0, 20, 2001)
    y = 0.8 + 0.05 * np.tanh(t - 1)
    fig = F.time_plot([F.Series("TU_pelec", t, y)], power, start_s=1.0)
    ax = fig.axes[0]
    assert ax.get_ylabel() == "Power [MW]"
    # drawn in MW: the curve's values are the pu times the rated power
    line = ax.get_lines()[-1]
    assert line.get_ydata().max() == pytest.approx(0.85 * unit.rated_turbine_power_mw,
                                                   rel=1e-3)
    right = ax.child_axes  # the per-unit scale
    assert right and right[0].get_ylabel() == f"[pu of {unit.rated_turbine_power_mw:g} MW]"
    # and in the CSV, with the unit in the header
    from campaign.report.style import curves_table

    header, columns = curves_table(fig)
    assert header == ["Time [s]", "Power: TU_pelec [MW]"]
    np.testing.assert_allclose(columns[1].max(), 0.85 * unit.rated_turbine_power_mw,
                               rtol=1e-3)


@pytest.mark.parametrize("label, unit_text", [("Power [MW]", "MW"),
                                              ("Frequency deviation [mHz]", "mHz"),
                                              ("Stroke [%]", "%")])
def test_every_figure_function_labels_its_axes_with_the_unit(label, unit_text):
    t = np.linspace(0, 20, 2001)
    s = F.Series("x", t, np.tanh(t - 1))
    axis = F.Axis(label, 10.0, "[pu]")
    for fig in (F.time_plot([s], axis, start_s=1.0, zoom=(0.5, 4.0, "First 3 s")),
                F.power_with_water_hammer([s], 1.0, None, ylabel=axis),
                F.stacked_time_plot([([s], axis), ([s], axis)], start_s=1.0),
                C.overlay_plot([C.Overlay(s, [F.Series("model", t, np.tanh(t - 1.1))])],
                               axis, start_s=1.0, zoom=(0.5, 4.0, "First 3 s"))):
        ylabels = [y for _, y in labels(fig) if y and y != "[pu]"]
        assert ylabels and all(f"[{unit_text}]" in y for y in ylabels), ylabels


def test_the_legend_is_above_the_axes_never_over_the_data():
    t = np.linspace(0, 20, 2001)
    series = [F.Series(f"curve {k}", t, np.tanh(t - k)) for k in range(6)]
    for fig in (F.time_plot(series, "Stroke [pu]", zoom=(0.0, 5.0, "First 5 s")),
                C.overlay_plot([C.Overlay(series[0], series[1:])], "Stroke [pu]", 1.0)):
        fig.canvas.draw()
        (legend,) = fig.legends
        box = legend.get_window_extent()
        for ax in fig.axes:
            assert box.y0 >= ax.get_window_extent().y1 - 0.5  # above every axis
            assert ax.get_legend() is None
        assert box.x1 <= fig.bbox.x1 + 0.5  # within the figure


def test_overlay_residuals_are_the_record_less_the_model():
    t = np.arange(0, 30, 0.01)
    model = 0.78 + 0.06 * (1 - np.exp(-np.maximum(t - 5, 0) / 3))
    measured = model + 0.01
    o = C.Overlay(F.Series("Test", t, measured), [F.Series("Plan's model", t, model)])
    (r,) = C.residuals(o)
    np.testing.assert_allclose(r.values, 0.01, atol=1e-12)
    # the changes from the initial level: an initial offset (a classical model's stroke)
    # leaves no residual
    offset = C.Overlay(F.Series("Test", t, model),
                       [F.Series("Classical model", t, model + 0.105)])
    (r,) = C.residuals(offset, deviation_start_s=5.0)
    np.testing.assert_allclose(r.values, 0.0, atol=1e-12)
    fig = C.overlay_plot([offset], F.Axis("Gate stroke change [%]", 100.0), start_s=5.0,
                         deviation=True)
    main, residual = fig.axes[:2]
    assert residual.get_ylabel() == "Residual [%]"
    # both curves start at 0 % change and end at 6 %
    for line in main.get_lines():
        if line.get_label() in ("Test", "Classical model"):
            y = line.get_ydata()
            assert y[0] == pytest.approx(0.0, abs=1e-9) and y[-1] == pytest.approx(6.0, abs=0.01)


def test_a_filtered_overlay_draws_the_raw_record_light_behind_and_filters_the_residual():
    from campaign.analysis.filters import butterworth_lowpass
    from campaign.report.chapters.test_figures import record_overlay

    rng = np.random.default_rng(1)
    t = np.arange(0, 40, 0.01)
    model = np.where(t > 5, 0.05, 0.0)
    measured = model + 0.004 * rng.standard_normal(t.size)
    filt = lambda y: butterworth_lowpass(y, 100.0, 0.5, 5)  # noqa: E731
    o = record_overlay("gate", "Test", t, measured, [F.Series("Plan's model", t, model)], filt)
    assert o.filtered is not None and o.measured.label == "Test, raw"
    (r,) = C.residuals(o)
    # the noise is filtered out of the residual, and the step at 5 s leaves no artefact
    inner = (t > 2) & (t < 38)
    assert np.abs(r.values[inner]).max() < 0.002 < np.abs(measured - model).max() / 5
    # the ends, where the forward-backward filter pads, are left blank (2 s at 0.5 Hz)
    from campaign.report.chapters.test_figures import test_filter

    view = test_filter(SimpleNamespace(filter_order=5, filter_cutoff_hz=0.5), 100.0)
    (r,) = C.residuals(record_overlay("gate", "Test", t, measured,
                                      [F.Series("Plan's model", t, model)], view))
    assert np.isnan(r.values[t < 2.0]).all() and np.isnan(r.values[t > 38.0]).all()
    assert np.isfinite(r.values[inner]).all()
    fig = C.overlay_plot([o], "Stroke [pu]", start_s=5.0)
    labels_drawn = [line.get_label() for line in fig.axes[0].get_lines()]
    assert "_Test, raw" in labels_drawn and "Test, filtered" in labels_drawn


def test_one_colour_per_signal_across_the_figures_of_every_kind():
    from campaign.report.style import MODEL_COLORS, SIGNAL_COLORS

    assert len(set(SIGNAL_COLORS.values())) == len(SIGNAL_COLORS)
    assert not set(SIGNAL_COLORS.values()) & set(MODEL_COLORS.values())


def test_figure_csv_has_one_column_per_abscissa_and_curve(tmp_path):
    from campaign.report.style import save_figure

    t1 = np.linspace(0, 10, 11)
    t2 = np.linspace(0, 10, 5)
    fig = F.time_plot([F.Series("Test", t1, t1 / 10), F.Series("Model", t2, t2 / 10 + 1e-17)],
                      F.Axis("Power [MW]", 100.0, "[pu]"))
    svg, png, csv = save_figure(fig, tmp_path / "figure-01-x.svg")
    assert svg.read_text().lstrip().startswith("<?xml")
    assert png.read_bytes().startswith(b"\x89PNG")
    lines = csv.read_text().splitlines()
    assert lines[0] == "Time [s],Power: Test [MW],Time [s] (2),Power: Model [MW]"
    assert lines[1] == "0,0,0,0" and lines[-1] == "10,100,,"
    assert len(lines) == 12


def test_flattened_svg_keeps_every_drawing_element():
    import io

    from campaign.report.style import flatten_svg, house_style

    fig = F.time_plot([F.Series("a", np.arange(10.0), np.arange(10.0))], "Stroke [pu]")
    buf = io.BytesIO()
    with house_style():
        fig.savefig(buf, format="svg")
    raw = buf.getvalue().decode()
    flat = flatten_svg(buf.getvalue()).decode()
    for tag in ("<path", "<text", "<use"):
        assert flat.count(tag) == raw.count(tag) > 0
    assert flat.count("<g") < raw.count("<g") / 2


def test_the_pss_diagram_carries_the_plans_settings():
    from campaign.plan import load_plan

    pss = load_plan(EXAMPLE).pss
    b = pss.bands[0]
    fig = diagrams.pss_diagram([(b.name, b.washout_s, b.gain_pu,
                                 [(ll.lead_s, ll.lag_s) for ll in b.lead_lags])],
                               pss.output_limit_pu, pss.exciter_gain_pu,
                               pss.voltage_transducer_s, pss.load_voltage_coefficient_np)
    texts = " | ".join(t.get_text() for t in fig.axes[0].texts)
    for want in (f"Tw = {b.washout_s:g} s", f"Ks\n{b.gain_pu:g} pu",
                 f"±{pss.output_limit_pu:g} pu", f"KA\n{pss.exciter_gain_pu:g} pu/pu",
                 f"TR = {pss.voltage_transducer_s:g} s",
                 f"Np = {pss.load_voltage_coefficient_np:g} pu/pu", "Sim_pelec"):
        assert want in texts, want
    two = diagrams.pss_diagram([("low", 10, 6, [(1, 0.5)]), ("high", 1, 2, [])], 0.1, 200,
                               0.02, 1.5)
    assert sum("Σ" == t.get_text() for t in two.axes[0].texts) == 3  # bands, exciter, load


def test_a_noisy_record_is_seen_filtered_with_the_raw_behind_and_raw_in_the_zoom():
    t = np.arange(0, 30, 0.01)
    y = np.where(t > 5, 0.8, 0.7) + 0.003 * np.random.default_rng(2).standard_normal(t.size)
    rec = F.Series("Gate stroke", t, y, "#2a9d3f", signal="gate")
    est = F.Series("estimate", t, y)  # no signal's record: drawn as it is
    main, zoom = F.filtered_view([rec, est], lambda v: np.full_like(v, 0.75))
    assert [s.label for s in main] == ["Gate stroke, raw", "Gate stroke", "estimate"]
    assert main[0].alpha is not None and main[0].color != rec.color  # light, opaque
    np.testing.assert_allclose(main[1].values, 0.75)
    assert [s.label for s in zoom] == ["Gate stroke", "estimate"]
    np.testing.assert_array_equal(zoom[0].values, y)
    fig = F.time_plot([rec], "Stroke [pu]", start_s=5.0, zoom=(4.5, 8.0, "First 3 s"),
                      filter_of=lambda v: np.full_like(v, 0.75))
    legend_labels = [t.get_text() for t in fig.legends[0].get_texts()] if fig.legends else []
    assert "Gate stroke, raw" not in legend_labels


def test_a_characteristic_is_drawn_in_engineering_units_with_its_base():
    g = np.linspace(0, 1, 11)
    fig = K.characteristic(g, [("polynomial", 0.9 * g, "#000000", "-")],
                           [("run", np.array([0.5]), np.array([0.45]))],
                           "Servomotor stroke G [%]", "Power P [MW]", x_per_pu=100.0,
                           y_per_pu=95.0, y_pu_label="(1 pu = 95 MW)")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "Servomotor stroke G [%]"
    assert ax.get_ylabel() == "Power P [MW] (1 pu = 95 MW)"
    x, y = ax.lines[0].get_data()
    np.testing.assert_allclose(x[-1], 100.0)
    np.testing.assert_allclose(y[-1], 0.9 * 95.0)
    px, py = ax.lines[1].get_data()
    np.testing.assert_allclose([px[0], py[0]], [50.0, 0.45 * 95.0])
    assert ax.get_xlim()[1] == pytest.approx(102.0)
