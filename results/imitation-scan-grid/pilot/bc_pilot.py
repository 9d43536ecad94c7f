"""Pilot of E38 (docs/experiments.md; a diagnostic, not a method): is the cloned student's ceiling
what it perceives? Behaviour cloning from the default expert (20 generated training rooms x 25
flights of a seed, its frames labelled) into four students of the same network and fit, each
flown 10 times in each of 20 generated rooms of seed 100 (no run trains or scores there):
    scan          the 26-value observation alone
    scan+grid     + the true clearance (privileged: the world's shapes) on an 11 x 11 x 3 grid,
                  +-1.5 m around the drone (body frame), heights -0.4 / 0 / +0.4 m, / 0.6 m
                  clipped to 1
    scan+grid_z0  + its middle height alone (121 values)
    scan+outline  + the same 121 points' clearance to the scan's outline, from the observation
                  alone (this script's own copy, before hydrone_sim.outline and
                  TaskConfig.scan_grid existed; the same geometry)
Run from the repository root (the outputs here: s<seed>*.json, s2_first.txt):
    scripts/in_env.sh python results/imitation-scan-grid/pilot/bc_pilot.py SEED 20 25 OUT.json \
        scan,scan+grid,scan+grid_z0,scan+outline
"""
import sys, json, time, math
import numpy as np
import torch
torch.set_num_threads(1)
from hydrone_sim.task import yaw_pitch
from pdsac_learner.evaluation.expert import Expert
from pdsac_learner.imitation import rooms, fly

G = np.linspace(-1.5, 1.5, 11)
ZS = (-0.4, 0.0, 0.4)
GX, GY, GZ = np.meshgrid(G, G, ZS, indexing="ij")
LOCAL = np.stack([GX.ravel(), GY.ravel(), GZ.ravel()], axis=1)  # body frame (x fwd, y left)
CLIP = 0.6


def grid(frame, world):
    yaw = yaw_pitch(frame.quaternion)[0]
    c, s = math.cos(yaw), math.sin(yaw)
    p = np.asarray(frame.position, dtype=np.float64)
    pts = np.empty_like(LOCAL)
    pts[:, 0] = p[0] + c * LOCAL[:, 0] - s * LOCAL[:, 1]
    pts[:, 1] = p[1] + s * LOCAL[:, 0] + c * LOCAL[:, 1]
    pts[:, 2] = p[2] + LOCAL[:, 2]
    d = np.min([sh.signed_distance(pts) for sh in world.walls + world.boxes + world.cylinders], axis=0)
    return (np.clip(d, 0.0, CLIP) / CLIP).astype(np.float32)


_XY = LOCAL[LOCAL[:, 2] == 0.0][:, :2]  # the middle height's 121 points


class Outline:
    """The z0 grid's clearance to the scan's outline (returns + segments between neighbouring
    returns), from the observation alone (what the 2-D scan knows)."""
    def __init__(self, n=23, range_max=10.0):
        from hydrone_sim.config import beam_angles
        a = beam_angles(n, 2 * math.pi)
        self.n, self.c, self.s, self.rmax = n, np.cos(a), np.sin(a), range_max
    def __call__(self, obs):
        scan = np.asarray(obs, dtype=np.float64)[: self.n]
        seen = scan < 1.0
        r = scan * self.rmax
        ax, ay = r * self.c, r * self.s
        bx, by = np.roll(ax, -1), np.roll(ay, -1)
        pair = seen & np.roll(seen, -1)
        px, py = _XY[:, 0:1], _XY[:, 1:2]
        dx, dy = bx - ax, by - ay
        L = dx * dx + dy * dy
        t = np.clip(((px - ax) * dx + (py - ay) * dy) / np.maximum(L, 1e-12), 0, 1)
        t = np.where(pair, t, 0.0)
        d = np.hypot(px - ax - t * dx, py - ay - t * dy)
        d = np.where(seen, d, np.inf)
        return (np.clip(d.min(axis=1), 0, CLIP) / CLIP).astype(np.float32)


OUTLINE = Outline()


class Tap:
    """The expert, plus each frame's grid kept (see_frame comes once before each action)."""
    def __init__(self, expert):
        self.e, self.grids, self.last = expert, [], None
    def see_frame(self, frame, goal, task):
        self.e.see_frame(frame, goal, task)
        self.last = grid(frame, task.world)
        self.grids.append(self.last)
    def plan(self, *a): return self.e.plan(*a)
    def reaches(self, *a): return self.e.reaches(*a)
    def __call__(self, obs): return self.e(obs)


class Net(torch.nn.Module):
    def __init__(self, n_in):
        super().__init__()
        self.f = torch.nn.Sequential(torch.nn.Linear(n_in, 256), torch.nn.ReLU(),
                                     torch.nn.Linear(256, 256), torch.nn.ReLU(),
                                     torch.nn.Linear(256, 3), torch.nn.Tanh())
    def forward(self, x): return self.f(x)


class Student:
    def __init__(self, net, tap, use_grid):
        self.net, self.tap, self.use_grid = net, tap, use_grid
    def act(self, obs, deterministic=True):
        u = self.use_grid
        x = (np.asarray(obs) if u is None else np.concatenate([obs, OUTLINE(obs)])
             if isinstance(u, str) else np.concatenate([obs, self.tap.last[u]]))
        with torch.no_grad():
            return self.net(torch.as_tensor(x, dtype=torch.float32)[None])[0].numpy()


def fit(x, y, seed, epochs=10):
    torch.manual_seed(seed)
    net = Net(x.shape[1])
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    X, Y = torch.as_tensor(x), torch.as_tensor(y)
    g = torch.Generator().manual_seed(seed)
    for _ in range(epochs):
        perm = torch.randperm(len(X), generator=g)
        tot = 0.0
        for i in range(0, len(X), 256):
            b = perm[i:i + 256]
            loss = ((net(X[b]) - Y[b]) ** 2).sum(1).mean()
            opt.zero_grad(); loss.backward(); opt.step()
            tot += float(loss.detach()) * len(b)
    return net, tot / len(X)


def main():
    seed, n_rooms, eps, out = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    t0 = time.time()
    tap = Tap(Expert())
    rng = np.random.default_rng([seed, 0])
    obs, lab = [], []
    for w in rooms(seed, n_rooms):
        o, y, _, _ = fly(w, None, tap, eps, rng)
        obs.append(o); lab.append(y)
    obs, lab = np.concatenate(obs), np.concatenate(lab)
    grids = np.array(tap.grids, dtype=np.float32)
    assert len(grids) == len(obs), (len(grids), len(obs))
    res = {"seed": seed, "frames": len(obs), "teach_s": round(time.time() - t0)}
    test = rooms(100, 20)
    z0 = np.arange(grids.shape[1]) % 3 == 1  # the middle height
    variants = {"scan": None, "scan+grid": slice(None), "scan+grid_z0": z0, "scan+outline": "o"}
    outl = np.array([OUTLINE(o) for o in obs], dtype=np.float32)
    for name in sys.argv[5].split(","):
        use = variants[name]
        x = (obs if use is None else np.concatenate([obs, outl], axis=1) if isinstance(use, str)
             else np.concatenate([obs, grids[:, use]], axis=1))
        net, loss = fit(x, lab, seed)
        tap2 = Tap(Expert())
        st = Student(net, tap2, use)
        r = np.random.default_rng([7, 100])
        counts = {"arrived": 0, "collision": 0, "timeout": 0}
        for w in test:
            _, _, o, _ = fly(w, st, tap2, 10, r)
            for k in o: counts[k] += 1
        res[name] = {"fit": round(loss, 4), **counts}
        print(json.dumps(res), flush=True)
    res["s"] = round(time.time() - t0)
    with open(out, "w") as f:
        json.dump(res, f)
    print(json.dumps(res), flush=True)


main()
