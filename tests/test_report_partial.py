"""Regenerating some scenes' pages keeps the others in the summary (from their stored runs)."""

from lcverify.report import write_report


def test_summary_keeps_the_scenes_not_rerun(tmp_path):
    write_report(tmp_path, ["anchoring-mappings"])
    page = (tmp_path / "anchoring-mappings.md").read_text()
    summary = write_report(tmp_path, [])  # nothing rerun: the summary comes from the stored run
    text = summary.read_text()
    assert "[anchoring-mappings](anchoring-mappings.md)" in text and "FAIL" not in text
    assert (tmp_path / "anchoring-mappings.md").read_text() == page  # its page left as it was
