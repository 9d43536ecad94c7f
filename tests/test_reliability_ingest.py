"""pdsac_learner.ingest: the learner's per-session account of batches, what the chaos run reads."""

import json

from pdsac_learner.ingest import IngestLog


def test_runs_of_sequences_show_the_gaps_and_the_file_holds_them(tmp_path):
    log = IngestLog(tmp_path / "ingest", 0xABC, signed=True, max_runs=3)
    for sequence in (0, 1, 2, 5, 6, 9):
        log.count(log.seen(1, 7, sequence), accepted=sequence != 6)
    log.count(log.seen(1, 8, 0), accepted=True)  # the same actor, restarted: a new session
    log.write(4, {"unsigned": 3, "forged": 1}, 2)
    data = json.loads((tmp_path / "ingest" / "0000000000000abc.json").read_text())
    assert data["nonce"] == "0000000000000abc" and data["signed"]
    assert (data["rejected_batches"], data["reject_kinds"], data["rejected_episodes"]) == (
        4, {"unsigned": 3, "forged": 1}, 2)
    first, second = data["sessions"]
    assert first == {"actor_id": 1, "session": "0000000000000007", "accepted": 5,
                     "rejected": 1, "runs": [[0, 2], [5, 6], [9, 9]]}
    assert second["session"] == "0000000000000008" and second["runs"] == [[0, 0]]
    log.seen(1, 7, 20)  # beyond max_runs the oldest run goes
    assert log.snapshot(0, {}, 0)["sessions"][0]["runs"] == [[5, 6], [9, 9], [20, 20]]


def test_sessions_are_bounded(tmp_path):
    log = IngestLog(tmp_path, 1, signed=False, max_sessions=2)
    for session in range(5):
        log.seen(1, session, 0)
    assert [s["session"] for s in log.snapshot(0, {}, 0)["sessions"]] == [
        "0000000000000003", "0000000000000004"]
    assert log.due(every=0.0)
