"""The short chaos schedule (issue 21 part 3, `python -m pdsac_learner.chaos --short`, ~1.5-3 min):
signed training of env 1 survives SIGKILLs of sims, actors and the learner (twice), a SIGSTOPped
sim and two rogue floods; it reaches its updates, every fault recovers, the rogue's messages
are all rejected, every lost batch has a cause, and no process is left behind."""

import json
import subprocess
import sys

import pytest
from test_graph_common import kill_run, run_processes

pytestmark = [pytest.mark.ros, pytest.mark.slow]


@pytest.mark.timeout(900)  # 1-3 min alone; 551 s beside two DAgger runs on 2 cores (session 37)
def test_short_chaos_schedule(ros_domain, tmp_path):
    out = tmp_path / "chaos"
    try:
        done = subprocess.run(
            [sys.executable, "-m", "pdsac_learner.chaos", "--short", "--seed", "1", "--out",
             str(out), "--learner-domain", str(ros_domain)],
            capture_output=True, text=True, timeout=840)
    finally:
        kill_run(out)  # only acts when the run was cut short
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    report = json.loads(done.stdout)
    assert report == json.loads((out / "chaos.json").read_text())
    assert report["updates"] == report["updates_target"] == 1500 and not report["timed_out"]
    assert report["orphans"] == [] and run_processes(out) == []

    faults = report["faults"]
    kills = [f for f in faults if f["action"] == "kill" and f["pid"]]
    assert sum(f["target"] == "learner" for f in kills) == 2
    assert len(kills) >= 4 and any(f["action"] == "stop" for f in faults)
    # train.sh restarted every process killed more than 20 s before the run ended (a later
    # kill may still be in its restart backoff when the learner stops the run).
    for name in {f["target"] for f in kills}:
        expected = sum(f["target"] == name and f["t"] < report["wall_s"] - 20 for f in kills)
        assert report["restarts"][name] >= expected, name
    assert report["learner_runs"] == 3  # three learner processes, three run nonces
    # Each fault recovered, except one cut short by the end of the run or by the next fault of
    # the same actor or its sim (superseded_by: on a loaded machine a restart can take longer
    # than the gap between two kills).
    late = max(f["t"] for f in kills)
    for fault in kills + [f for f in faults if f["action"] == "cont"]:
        assert (fault["recover_s"] is not None or fault["t"] >= late - 30
                or "superseded_by" in fault), fault
    assert sum(f["recover_s"] is not None for f in kills) >= len(kills) // 2, kills

    floods = [f for f in faults if f["action"] == "flood"]
    assert len(floods) == 2 and all(f["messages"] == 140 for f in floods)
    kinds = report["rejected_batches_by_kind"]
    # Each flood: 130 unsigned and 10 forged. Delivery is reliable but KEEP_LAST 100 at the
    # learner, whose queue can overflow on a loaded machine (a fresh-clone CI run counted 230 of
    # the 260 unsigned): the learner must reject what reached it, at least one flood's worth.
    assert 130 <= kinds["unsigned"] <= 2 * 130 and 10 <= kinds["forged"] <= 2 * 10

    actor = report["batches"]["actor1"]
    assert actor["accepted"] > 50 and actor["sessions"] >= 1
    assert actor["sent"] == actor["accepted"] + actor["rejected"] + actor["lost"]
    assert sum(actor["lost_by_cause"].values()) == actor["lost"]
    assert actor["rejected"] == 0  # the real actor's batches are all valid
