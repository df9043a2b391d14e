"""Per attempt of a run: generations, walk probes, the first probe that covered >= 19 m in 20 s, and the first
that counted (pilot P10, notebook arms.md). Reads the checkpoints under /work/p10 (session 12)."""
import sys, glob, torch, pandas as pd, numpy as np
for s in range(5):
    root=f"/work/p10/results/checkpoints/normal/seed{s}/32acb2ea0b61"
    for k, path in enumerate([f"{root}/checkpoint.pt"]+sorted(glob.glob(f"{root}/attempt*/checkpoint.pt"), key=lambda p:int(p.split('attempt')[1].split('/')[0]))):
        ck=torch.load(path, map_location="cpu", weights_only=False)
        curve=ck.get("curve") or ck.get("learning_curve") or ck.get("history")
        if curve is None:
            print(s, path, list(ck.keys())[:30]); sys.exit()
        df=pd.DataFrame(curve)
        pr=df.dropna(subset=["probe_distance_m"])
        far=pr[pr.probe_distance_m>=19.0]
        walk=pr[pr.probe_walks>0]
        print(f"seed {s} attempt {path.split('/')[-2] if 'attempt' in path else 'attempt0'}: gens {int(df.generation.max())+1}, probes {len(pr)}, first >=19 m {int(far.generation.min()) if len(far) else None}, n >=19 m {len(far)}, first counted {int(walk.generation.min()) if len(walk) else None}, n counted {len(walk)}")
