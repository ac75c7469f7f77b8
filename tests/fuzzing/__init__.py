"""Fuzzing of studio's readers (issue 12), shared by the test suite (a few hundred cases with
hypothesis) and `scripts/fuzz.py` (10,000 seeded cases a run).

Every mutator takes a `random.Random` (hypothesis's `st.randoms()` in the tests, so cases shrink;
`random.Random(seed)` in the script, so a case is reproduced from its seed). Every oracle
(`check_*`) runs one case and returns LOADED (accepted, and what is asserted about it held) or
REFUSED (the reader's typed error, naming the file and the line or field, or the stream's count of
the bad input); anything else it raises, and that is a bug.
"""

LOADED, REFUSED = "loaded", "refused"
