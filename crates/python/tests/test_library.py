"""Cell libraries from Python: the embedded default, files, a build, a library for another ship."""

import pytest

import cgtc


def test_the_default_library_is_the_paper_ship_at_r_600():
    lib = cgtc.Library.default()
    assert lib.vessel == "paper-usv"
    assert lib.radius_m == 600.0
    cells = lib.cells()
    assert len(cells) == len(lib) > 100
    assert list(cells["rudder_deg"]) == sorted(cells["rudder_deg"])
    lo, hi = lib.rudder_range_deg
    assert cells["rudder_deg"][0] == lo and cells["rudder_deg"][-1] == hi
    # The port limit cell turns -90°, by the hold-time calibration (docs/cgtc-model.md).
    assert cells["heading_change_deg"][0] == pytest.approx(-90.0, abs=1e-6)


def test_a_saved_library_loads_with_the_same_checksum(tmp_path):
    lib = cgtc.Library.default()
    path = tmp_path / "lib.ron"
    lib.save(path)
    again = cgtc.Library.load(path)
    assert again.checksum == lib.checksum
    assert again.to_text() == lib.to_text()


def test_an_edited_library_is_refused(tmp_path):
    text = cgtc.Library.default().to_text()
    path = tmp_path / "edited.ron"
    path.write_text(text.replace("hold_time_s: ", "hold_time_s: 1", 1))
    with pytest.raises(cgtc.LibraryError) as e:
        cgtc.Library.load(path)
    assert "checksum" in str(e.value)


def test_building_the_default_settings_gives_the_embedded_library_byte_for_byte():
    built = cgtc.Library.build("paper-usv", radius_m=600.0)
    assert built.to_text() == cgtc.Library.default().to_text()


def test_a_built_library_plans_and_a_library_for_another_ship_is_refused():
    # 1° between cells instead of 0.5°. (At 2° or 5° the interpolated cells drift from the
    # re-simulated track by more than the audit allows: such plans come back failed.)
    coarse = cgtc.Library.build("paper-usv", radius_m=600.0, rudder_step_deg=1.0)
    assert coarse.vessel == "paper-usv" and len(coarse) < len(cgtc.Library.default())
    p = cgtc.plan(cgtc.bundled_scenario("small-obstacle"), planner="step", library=coarse)
    assert p.reached, p.reason
    s = cgtc.bundled_scenario("small-obstacle")
    s["own_ship"]["vessel"] = "kvlcc2-l7"
    with pytest.raises(cgtc.LibraryError) as e:
        cgtc.plan(s, library=coarse)
    assert "built for paper-usv" in str(e.value)
