#!/bin/sh
# Screen of model variants (issue 23 item 3): fig4 on the calibration grid plus 0.04, 0.05, so one
# run gives sigma_ini, eps_hys, eps_irr (summary.json) and the means at T (shard JSON).
B=./qmep-a3acd06
A=0.015,0.0175,0.02,0.0225,0.025,0.0275,0.03,0.04,0.05,0.055,0.06,0.0625,0.065,0.0675,0.07,0.0725,0.075,0.08,0.085,0.09,0.1,0.11
while pgrep -f "queue1.sh" >/dev/null; do sleep 30; done
run() { name=$1; shift
  mkdir -p screen/$name
  echo "$B figure fig4 --realizations 48 --amps \$A --readout-amps 0.01 --no-progress --shard 1/1 --out screen/$name $*" > screen/$name/command
  nice -n 19 /usr/bin/time -v $B figure fig4 --realizations 48 --amps $A --readout-amps 0.01 --no-progress --shard 1/1 --out screen/$name "$@" > screen/$name/log 2>&1
}
run paper
run hybrid --rule hybrid
run law1264-0 --prep law:1.264:0
run law12-05 --prep law:1.2:0.5
run phys-law1264-0 --strength physical --prep law:1.264:0
run phys-thermal2 --strength physical --prep thermal:2:aged:1.5
run hybrid-a15 --rule hybrid --strength 1.5
run a13-law12-05 --strength 1.3 --prep law:1.2:0.5
run full-release --strength full-release
