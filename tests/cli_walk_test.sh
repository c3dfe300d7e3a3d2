#!/bin/sh
# sprung tests — cli_walk_test.sh: `sprung walk` and `sprung study seed001`: exit codes and
# messages for good and bad input (unknown gait, model or location, a stiffness <= 0, a gait
# table with a gap or a non-periodic end, a fall).
# usage: cli_walk_test.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

. "$(dirname "$0")/cli_lib.sh"

expect 0 "--compliance hip|knee|ankle|none" -- walk --help
expect 0 "walk or run the seed 001 standard man" -- --help
expect 0 "seed001" -- study --help
expect 0 "usage: sprung study seed001" -- study seed001 --help
expect 2 "--gait 'jog' is unknown (walk, run)" -- walk --gait jog
expect 2 "--model 'III' is unknown (I, II)" -- walk --model III
expect 2 "--compliance 'elbow' is unknown (hip, knee, ankle, none)" -- walk --compliance elbow
expect 2 "--mode 'velocity' is unknown (motion, torque)" -- walk --mode velocity
expect 2 "stiffness must be positive (got 0 N/m" -- walk --compliance knee --stiffness 0
expect 2 "stiffness must be positive (got -17500 N/m" -- walk --compliance knee --stiffness -17500
expect 2 "Ka, Kb, Kc, Kd, Ke or a value in N/m" -- walk --compliance knee --stiffness Kz
expect 2 "needs --compliance hip, knee or ankle" -- walk --stiffness Kc
expect 2 "--duration must be in (0, 600] s" -- walk --duration 0
expect 2 "unknown option '--bogus'" -- walk --bogus 1
expect 2 "option --gait needs a value" -- walk --gait
expect 2 "unknown option '--bogus' for study seed001" -- study seed001 --bogus
# the integrator options of walk and the studies
expect 2 "--integrator 'leapfrog' is unknown (euler, rk4, dopri5, bdf)" -- walk --integrator leapfrog
expect 2 "--rtol must be a positive, finite tolerance (got '0')" -- walk --rtol 0
expect 2 "--atol must be a positive, finite tolerance (got '-1e-9')" -- walk --atol -1e-9
expect 2 "--rtol: 'nan' is not a finite number" -- walk --rtol nan
expect 2 "--integrator 'rk5' is unknown" -- study seed001 --integrator rk5
expect 2 "--rtol must be a positive, finite tolerance" -- study seed001 --rtol -1
expect 2 "--integrator 'rk5' is unknown" -- study seed003 --integrator rk5
expect 2 "--atol must be a positive, finite tolerance" -- study seed003 --atol 0
expect 2 "--dt must be in (0, 0.01] s" -- study seed003 --dt 0
expect 0 "distance travelled" -- walk --duration 0.05 --integrator dopri5 --rtol 1e-5 --atol 1e-7
expect 1 "/nonexistent/gait/standard_man_70kg_1720mm_planar_model_params.csv: cannot open" -- walk --data /nonexistent

# gait tables: Winter's, with a gap (the 24 % row removed) and with a non-periodic end (the knee
# 20 deg off in the last row)
winter="$src/data/gait/winter_walking_normal_cadence_joint_angles_grf.csv"
grep -v '^24,' "$winter" > "$tmp/gap.csv"
awk -F, 'BEGIN { OFS = "," } /^98,/ { $3 = $3 + 20 } { print }' "$winter" > "$tmp/end.csv"
cp "$winter" "$tmp/good.csv"
expect 1 "gap.csv:15: gap in the table: pct_gc goes from 22 to 26" -- walk --table "$tmp/gap.csv" --duration 0.01
expect 1 "end.csv:52: non-periodic end: column 'knee_flex_r_deg'" -- walk --table "$tmp/end.csv" --duration 0.01
expect 0 "distance travelled" -- walk --table "$tmp/good.csv" --duration 0.05
expect 0 "running (table, periodic spline)" -- walk --gait run --profile table --duration 0.05
expect 2 "--profile 'spline' is unknown (fourier, table)" -- walk --profile spline
expect 2 "--dt must be in (0, 0.01] s or auto" -- walk --dt 0

# a short run: text, JSON, trace and plot
expect 0 "mean CoM forward speed" -- walk --gait run --compliance knee --stiffness Kd --duration 0.3
expect 0 '"mean_speed":' -- walk --compliance ankle --stiffness 50000 --duration 0.2 --json
expect 0 "tracking (motion input)" -- walk --model II --duration 0.2 --trace "$tmp/t.csv" --plot "$tmp/p.svg" --every 0.01
head -1 "$tmp/t.csv" | grep -q '^t,q:wall_x,q:wall_z,q:hip_r,q:knee_r,q:ankle_r' && echo "ok: trace header" || { echo "FAIL: trace header"; fails=$((fails+1)); }
[ "$(wc -l < "$tmp/t.csv")" -ge 20 ] && echo "ok: trace rows" || { echo "FAIL: trace rows"; fails=$((fails+1)); }
grep -q '<svg' "$tmp/p.svg" && echo "ok: plot" || { echo "FAIL: plot"; fails=$((fails+1)); }
# the motion-input torques replayed open loop on free joints: the robot falls, with a message and status 1
expect 1 "the robot fell at t = " -- walk --mode torque --torque-mode replay --joint-stops off --duration 2
# torque input's default: the PD about the profile, its gains reported; K1 as the mount
expect 0 "kp 500 / 500 / 150 N m/rad, kd 50 / 30 / 6 N m s/rad" -- walk --mode torque --duration 0.2
expect 0 "compression only, travel 8 mm to the stop (700 N); the other joints rigid" -- walk --compliance knee --k1-stop-force 700 --k1-sides one --duration 0.05
expect 2 "--torque-mode 'pid' is unknown (pd, replay, feedback)" -- walk --torque-mode pid
expect 2 "--pd-kp '1,2': expected three numbers hip,knee,ankle" -- walk --pd-kp 1,2
expect 2 "--pd-kd '1,-2,3': gains must be finite and not negative" -- walk --pd-kd 1,-2,3
expect 2 "--k1-sides 'three' is unknown (one, two)" -- walk --k1-sides three
expect 2 "--k1-stop-force must be positive or inf" -- walk --k1-stop-force 0
expect 2 "--ff-harmonics must be a finite number >= 0" -- walk --ff-harmonics -1
expect 2 "--joint-stops 'yes' is unknown (on, off)" -- walk --joint-stops yes

# the foot and pelvis options; the sensitivity run of seed 001 on one choice, 0.2 s per run
expect 2 "--foot 'box' is unknown (points, arc)" -- walk --foot box
expect 2 "--foot-spheres must be an integer in .3, 32. (got '2')" -- walk --foot arc --foot-spheres 2
expect 1 "foot_radius 0.05 m must exceed half the heel-toe distance" -- walk --foot arc --foot-radius 0.05
expect 0 "foot: 5 spheres on an arc of radius 0.4 m; pelvis tilt 4.0 deg" -- walk --foot arc --foot-radius 0.4 --foot-spheres 5 --pelvis-tilt 4deg --duration 0.05
expect 0 '"heel_share":' -- walk --foot arc --duration 0.05 --json
expect 2 "--vary needs --sensitivity" -- study seed001 --vary foot
expect 2 "--vary 'shoe' is not an unpublished choice of seed 001" -- study seed001 --sensitivity --vary shoe
expect 0 "which choice moves each metric most" -- study seed001 --sensitivity --vary foot --duration 0.2 --jobs 2 --out "$tmp/sens"
grep -q '"name":"foot"' "$tmp/sens/seed001_sensitivity.json" && echo "ok: sensitivity json" || { echo "FAIL: sensitivity json"; fails=$((fails+1)); }
finish "walk cli"
