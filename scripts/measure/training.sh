#!/usr/bin/env bash
# The tables of docs/results/training.md: the shipped policy's training run (8000 episodes), the
# ablation of every encoder and RL baseline (1500 episodes each on 16x16x6, evaluated on 200 unseen
# maps), Experiment 1 on paper-2d (six attention variants, seeds 1-3) and training in the closed
# loop (a 960-episode closed-loop checkpoint flown on the 14 traffic families of the closed-loop
# sweep, paired with the shipped policy and replanning A*). Training CPU s = user + sys of each
# train process, beside the wall time summary.json records. Several hours in full; QUICK=1 trains
# one algorithm per table for 16 episodes (8x8x3 maps, or paper-2d), evaluates on 3 and flies one
# family of 2 episodes.
#
#   scripts/measure/training.sh [--quick] OUT_DIR
#
# Writes OUT_DIR/{shipped,ablation,paper-2d,closed-loop-training}.{csv,md}; the policies stay in
# OUT_DIR/raw/ (never over models/). See scripts/measure/lib.sh for GMAPONET and RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
measure_init training "$@"
cd "$measure_root"

env=(--env procedural --size 16x16x6 --density 0.2 --moving 6)
shipped_episodes=8000 episodes=1500 eval_episodes=200 paper_episodes=160 seeds=(1 2 3) closed_episodes=960
if ((quick)); then
  env=(--env procedural --size 8x8x3 --density 0.2 --moving 2)
  shipped_episodes=16 episodes=16 eval_episodes=3 paper_episodes=16 seeds=(1) closed_episodes=16
fi

train() {  # DIR train-options...: CPU seconds in DIR.cpu
  local dir=$1
  shift
  cpu_run "$dir.json" "$gmaponet" train "$@" --out "$dir"
  echo "$cpu_s" >"$dir.cpu"
}

# The shipped policy's recipe.
train "$raw/shipped" "${env[@]}" --algo gmaponet --episodes "$shipped_episodes" --seed 1
table shipped "$raw/shipped" "$raw/shipped.cpu"

# Ablation: LABEL|train options (the algorithm and its variant).
rows=(
  "grpo (mlp)|--algo grpo"
  "gat_grpo (gat)|--algo gat_grpo"
  "mha_grpo (mha)|--algo mha_grpo"
  "self_grpo (self: single-head self-attention, our reading)|--algo self_grpo"
  "inter_grpo (inter: the agent's node attends to the window, our reading)|--algo inter_grpo"
  "pos_grpo (pos: self-attention + learned slot embedding, our reading)|--algo pos_grpo"
  "gmaponet (gat_mha)|--algo gmaponet"
  "gmaponet, \`--grpo group\` (canonical GRPO, no value net)|--algo gmaponet --grpo group"
  "ppo (mlp; PPO baseline: no rollback, value net on λ-returns)|--algo ppo"
  "trpo (mlp; δ = 0.01, CG + line search)|--algo trpo"
  "a3c (mlp; A3C's loss, synchronous A2C updates, 5-step returns)|--algo a3c"
  "dqn (mlp; Double DQN, replay, target net, ε 1 → 0.05 over 500 episodes)|--algo dqn"
  "gmaponet, \`--policy-step normalized\` (eq 11, lr 1e-3), 160 episodes|--algo gmaponet --policy-step normalized|160")
((quick)) && rows=("${rows[0]}")
specs=()
i=0
for r in "${rows[@]}"; do
  IFS='|' read -r label options stop <<<"$r"
  read -r -a opts <<<"$options"
  dir="$raw/ablation-$i"
  train "$dir" "${env[@]}" "${opts[@]}" --episodes "${stop:-$episodes}" --seed 1
  if [[ -n ${stop:-} ]]; then
    specs+=("$label=$dir,-,$dir.cpu")
  else
    cpu_run "$dir-eval.json" "$gmaponet" eval --policy "$dir" "${env[@]}" --episodes "$eval_episodes" --seed 1
    specs+=("$label=$dir,$dir-eval.json,$dir.cpu")
  fi
  i=$((i + 1))
done
table ablation "${specs[@]}"

# Experiment 1 on paper-2d: the six attention variants, seeds 1-3.
algos=(self_grpo inter_grpo pos_grpo gat_grpo mha_grpo gmaponet)
((quick)) && algos=(gmaponet)
specs=()
for a in "${algos[@]}"; do
  dirs=()
  for s in "${seeds[@]}"; do
    train "$raw/paper-2d-$a-s$s" --env paper-2d --algo "$a" --episodes "$paper_episodes" --seed "$s"
    dirs+=("$raw/paper-2d-$a-s$s")
  done
  enc=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['encoder'])" "${dirs[0]}/summary.json")
  specs+=("$a ($enc)=$(IFS=,; echo "${dirs[*]}")")
done
table paper-2d "${specs[@]}"

# Training in the closed loop: the shipped recipe on fly's stochastic traffic, its checkpoint flown on
# the traffic families of the closed-loop sweep beside the shipped policy and replanning A*.
train "$raw/closed-loop" "${env[@]}" --algo gmaponet --episodes "$closed_episodes" --seed 1 --closed-loop \
  --deviation 1 --noncooperative 0.2
families=("16x16x6:10 20 40 60" "32x32x8:20 40 60") levels=(0 1) count=20
((quick)) && families=("16x16x6:10") levels=(1) count=2
for f in "${families[@]}"; do
  size=${f%%:*}
  for m in ${f#*:}; do
    for d in "${levels[@]}"; do
      fam="$size-m$m-d$d"
      for who in shipped:models/gmaponet-3d:gmaponet,gmaponet_shield,astar_replan closed-loop:$raw/closed-loop:gmaponet,gmaponet_shield; do
        IFS=: read -r tag pol planners <<<"$who"
        [[ -f $raw/fly-$tag/$fam/summary.json ]] && continue
        OK_CODES="0 1" cpu_run "$raw/fly-$tag-$fam.out" "$gmaponet" fly --procedural "$size" --density 0.2 --moving "$m" --map-seed 1000 \
          --count "$count" --seed 1 --deviation "$d" --planners "$planners" --policy "$pol" --out "$raw/fly-$tag/$fam"
      done
    done
  done
done
table closed-loop-training "shipped \`gmaponet\`=$raw/fly-shipped:gmaponet" \
  "closed-loop, $closed_episodes episodes, \`gmaponet\`=$raw/fly-closed-loop:gmaponet" \
  "shipped \`gmaponet_shield\`=$raw/fly-shipped:gmaponet_shield" \
  "closed-loop, $closed_episodes episodes, \`gmaponet_shield\`=$raw/fly-closed-loop:gmaponet_shield" \
  "\`astar_replan\`=$raw/fly-shipped:astar_replan"
