"""doc/bad_input.md against the tests it names: every row's message must be asserted in its test
file (the table cannot promise a message nobody checks), and the table holds at least 40 bad
inputs."""
import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[2]
TESTS = REPO / "tests"


def rows():
    out = []
    for line in (REPO / "doc" / "bad_input.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 5 or cells[0] in ("style", "component") or set(cells[0]) <= {"-"}:
            continue
        out.append(cells)
    return out


def test_every_quoted_message_is_asserted_by_the_named_test():
    missing = []
    for component, bad, kind, message, test in rows():
        msg = re.fullmatch(r"`(.*)`", message).group(1)
        name = re.search(r"`([^`]+\.(?:py|txt))", test).group(1)
        path = next((p for p in [TESTS / name, REPO / name, *TESTS.glob(f"*/{name}")] if p.is_file()), None)
        assert path is not None, f"{name} (row: {bad})"
        source = path.read_text()
        # the message as written in the source: python string escapes of quotes and backslashes
        variants = {msg, msg.replace("'", "\\'"), msg.replace("(", "\\(").replace(")", "\\)")}
        if not any(v in source for v in variants):
            missing.append(f"{name}: {msg}")
    assert not missing, missing


def test_the_table_holds_at_least_40_bad_inputs():
    assert len(rows()) >= 40
