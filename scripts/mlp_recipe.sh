# shellcheck shell=bash
# The shipped all-MLP model's training schedule (models/mlp.json), sourced by every script that
# trains one with it (train_mlp.sh, train_mlp_ensemble.sh, mlp_ablation.sh full), so that the
# ensemble's members and the full ablation's variants differ from models/mlp.safetensors only
# in what they say: 20,000 iterations of Adam, lr x1/30 after 15,000, a checkpoint every 500,
# monitoring every 2000. The shipped MLPs trained on all six training subjects and monitored
# the test subject's windows (reported only, test.csv; no model was chosen on them, but see
# models/mlp-ensemble.json): --validate-on test reproduces that, where the default would hold
# subject 9 out (docs/spec/validation.md).
# shellcheck disable=SC2034  # used by the scripts that source this file
mlp_recipe=(--model mlp --iterations 20000 --lr-drops 15000:0.0333333333333
            --checkpoint-every 500 --validate-every 2000 --validate-on test)
# The ensemble members' fine-tune (train_mlp_ensemble.sh): from a trained member (--init),
# 3000 more iterations with two passes per window, the second fed the first's prediction
# (--mlp-rollout 2), fresh Adam at lr 3e-5, x1/3 after 1500.
mlp_rollout_tune=(--model mlp --iterations 3000 --lr 3e-5 --lr-drops 1500:0.333333333333
                  --mlp-rollout 2 --checkpoint-every 250 --validate-every 1000 --validate-on test)
