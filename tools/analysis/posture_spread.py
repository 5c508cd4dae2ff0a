# The spread of the training subjects' mean postures and subject 5's offset from their mean, per dim
# in normalised units (std of the three actions' training frames; root dims and constant dims
# left out): what --posture-jitter STD should be of the order of. /usr/bin/python3 (numpy).
import io, subprocess, numpy as np, os
D="../shared/data/h3.6m/dataset"
TRAIN=(1,6,7,8,9,11)
def load(p):
    t=subprocess.run(["zstd","-dc",p],capture_output=True,check=True).stdout.decode()
    return np.loadtxt(io.StringIO(t),delimiter=",")
acts=("walking","eating","smoking")
data={}
for a in acts:
    for s in TRAIN+(5,):
        for k in (1,2):
            p=f"{D}/S{s}/{a}_{k}.txt.zst"
            if os.path.exists(p): data[(a,s,k)]=load(p)
train=np.concatenate([v for (a,s,k),v in data.items() if s!=5])
std=train.std(0); keep=std>1e-4; keep[:6]=False
for a in acts:
    means={s:np.concatenate([v for (aa,ss,k),v in data.items() if aa==a and ss==s]).mean(0) for s in TRAIN+(5,) if any(aa==a and ss==s for (aa,ss,k) in data)}
    tm=np.stack([means[s] for s in means if s!=5])
    spread=(tm.std(0)/np.where(keep,std,1))[keep]
    off5=((means[5]-tm.mean(0))/np.where(keep,std,1))[keep]
    print(a, "between-train-subject std of means (norm units): median %.2f mean %.2f  p90 %.2f"%(np.median(spread),spread.mean(),np.percentile(spread,90)),
          "| S5 offset: rms %.2f median|.| %.2f p90 %.2f"%(np.sqrt((off5**2).mean()),np.median(abs(off5)),np.percentile(abs(off5),90)))
