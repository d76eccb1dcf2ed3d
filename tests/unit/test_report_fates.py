"""The report's parcel-fate table and its caveat on v1912's 'system' escape count."""

from lptfoam.report.html import _fate_note, _fate_rows


def _metrics(system_escapes: int, removed: int) -> dict:
    return {
        "fates": {
            "system": {"escape": [system_escapes, 0.0126]},
            "walls": {"stick": [0, 0.0]},
            "_injected_mass": 0.511478,
            "_parcels_removed": removed,
        }
    }


def test_rows_skip_private_keys_and_give_the_share_of_injected_mass():
    rows = _fate_rows(_metrics(611, 0))
    assert [r[:3] for r in rows] == [("system", "escape", "611"), ("walls", "stick", "0")]
    assert rows[0][3].endswith("2.463%")  # 0.0126 / 0.511478


def test_note_when_system_escapes_are_not_parcels_gone():
    # Goldschmidt tutorial at 0.1 s: 611 'system' escapes, 24750 parcels added and present
    note = _fate_note(_metrics(611, 0))
    assert "611" in note and "= 0" in note and "at least 611 of them are still" in note


def test_no_note_when_the_count_agrees_falls_short_or_is_unknown():
    assert _fate_note(_metrics(5, 5)) == ""
    # an outlet (in 'system') and a wall set to escape (not in it): real losses, no caveat
    assert _fate_note(_metrics(100, 159)) == ""
    assert _fate_note(_metrics(0, 0)) == ""
    assert _fate_note({"fates": {"system": {"escape": [3, 0.1]}}}) == ""
