#!/usr/bin/env bash
# make-pinocchio-fixtures.sh — regenerate the Pinocchio golden fixtures of rodyn's tests.
#
#   scripts/make-pinocchio-fixtures.sh          (run from the workspace root)
#
# For each bundled robot models/urdf/<robot>.urdf it writes
#   crates/rodyn/tests/fixtures/pinocchio/<robot>/
#     states.csv    oracle.sh random-states --n 200 --seed 7   (q, qd, qdd, tau)
#     rnea.csv      tau1..taun  = rnea(q, qd, qdd)
#     aba.csv       qdd1..qddn  = aba(q, qd, tau)
#     crba.csv      m1_1..mn_n  (full symmetric M, row-major)
#     gravity.csv   tau1..taun  = g(q)
#     coriolis.csv  c1_1..cn_n  (Pinocchio's computeCoriolisMatrix, row-major)
#     energy.csv    kinetic,potential
#     rnea_derivatives.csv  dtau_dq1_1..dtau_dqn_n, dtau_dv1_1..  (at q, qd, qdd; row-major), and
#     aba_derivatives.csv   dqdd_dq1_1.., dqdd_dv1_1.., minv1_1..  (at q, qd, tau), on the first
#                           $DERIV_STATES states
#     joints.txt    oracle.sh joints (Pinocchio's joint order, types, parents, limits)
#     bodies.csv    Pinocchio's model after URDF parsing: per joint, the body inertia (mass, com,
#                   tensor about the com, body frame) and the joint placement in the parent body
#     frames.csv    oracle.sh frames (every frame: name, parent joint, Pinocchio type)
#     frame/NAME.csv  oracle.sh frame --frame NAME on the first $FRAME_STATES states: world pose,
#                   Jacobian (LOCAL_WORLD_ALIGNED) and its time derivative, for the frames FRAMES_<robot>
#     regressor.csv y1_1..yn_10n = computeJointTorqueRegressor for the first 20 states (NREG)
#     parameters.csv pi1..pi10n, the model's dynamic parameters (oracle.sh regressor's `# pi=` line)
# and crates/rodyn/tests/fixtures/pinocchio/README.md (command, Pinocchio version).
# The same is done for models/urdf/dual_panda.urdf (not bundled in the binary; made by
# scripts/make-dual-panda.py) and for the synthetic test robots of
# crates/rodyn/tests/fixtures/pinocchio/urdf/ (tree_mix.urdf: features the bundled robots lack).
#
# Needs the Pinocchio oracle of ../shared/anchors (override with ANCHORS=dir); see its
# README.md. The files are committed: rodyn's tests read them and never need Python.
set -euo pipefail

ANCHORS="${ANCHORS:-../shared/anchors}"
ORACLE="$ANCHORS/oracle.sh"
OUT="crates/rodyn/tests/fixtures/pinocchio"
# models/urdf/R.urdf; dual_panda (19 DOF, two Pandas on a torso) is made by scripts/make-dual-panda.py
ROBOTS=(ur5_robot panda kinova finger_edu double_pendulum_continuous dual_panda)
SYNTHETIC=(tree_mix)                                                     # $OUT/urdf/R.urdf
N=200
SEED=7
# Frames whose pose, Jacobian and J̇ are fixed (oracle.sh frame), on the first FRAME_STATES states.
FRAME_STATES=40
FRAMES_ur5_robot=(tool0 ee_fixed_joint wrist_2_link base)
FRAMES_panda=(panda_hand panda_hand_tcp panda_leftfinger panda_rightfinger)
FRAMES_kinova=(j2s6s200_end_effector j2s6s200_link_finger_tip_2)
FRAMES_finger_edu=(finger_tip_link finger_upper_link)
FRAMES_double_pendulum_continuous=(link2)
FRAMES_dual_panda=(left_panda_hand right_panda_hand)
FRAMES_tree_mix=(alpha_tip slide_end plate_arm zed_link beta_link)
NREG=20   # states of regressor.csv (n x 10n values each)
NFEXT=20  # states of fext.csv (external forces), robots without continuous joints (nq = nv)
FEXT_ROBOTS=(ur5_robot panda dual_panda)
DERIV_STATES=50   # states of rnea_derivatives.csv and aba_derivatives.csv (2 or 3 n x n each)

if [ ! -f Cargo.toml ] || [ ! -d crates/rodyn ] || [ ! -d models/urdf ]; then
  echo "error: run this script from the workspace root (where Cargo.toml and models/urdf are)" >&2
  exit 2
fi
if [ ! -x "$ORACLE" ]; then
  echo "error: $ORACLE not found or not executable (set ANCHORS=path/to/anchors)" >&2
  exit 2
fi

PIN_VERSION="$("$ORACLE" python -c 'import pinocchio; print(pinocchio.__version__)')"
NUMPY_VERSION="$("$ORACLE" python -c 'import numpy; print(numpy.__version__)')"

# Everything goes to a temporary folder first, so that a failure leaves the old fixtures intact.
mkdir -p "$OUT"
TMP="$(mktemp -d "$OUT/.tmp.XXXXXX")"
trap 'rm -rf "$TMP"' EXIT

# Pinocchio's own model: body inertias and joint placements (bodies.csv).
dump_bodies() {
  "$ORACLE" python - "$1" <<'PY'
import sys
import pinocchio as pin

model = pin.buildModelFromUrdf(sys.argv[1])
cols = ["joint", "mass", "cx", "cy", "cz", "ixx", "iyy", "izz", "ixy", "iyz", "ixz", "px", "py", "pz"]
cols += [f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
print(",".join(cols))
for i in range(1, model.njoints):
    Y, M = model.inertias[i], model.jointPlacements[i]
    I = Y.inertia
    vals = [Y.mass, *Y.lever, I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[1, 2], I[0, 2], *M.translation]
    vals += [M.rotation[r, c] for r in range(3) for c in range(3)]
    print(",".join([model.names[i]] + ["%.17g" % float(v) for v in vals]))
PY
}

# External forces (fext.csv): random forces on every body (seed 11, uniform in [-5, 5], local
# joint frames, [fx, fy, fz, mx, my, mz]) for the first NFEXT states, and Pinocchio's rnea, aba
# (at the states' tau), computeRNEADerivatives and computeABADerivatives with them.
dump_fext() {
  "$ORACLE" python - "$1" "$2" "$3" <<'PY'
import sys
import numpy as np
import pinocchio as pin

model = pin.buildModelFromUrdf(sys.argv[1])
data = model.createData()
assert model.nq == model.nv, "fext.csv needs nq = nv (no continuous joints)"
n, count = model.nv, int(sys.argv[3])
states = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1, ndmin=2)[:count]
rng = np.random.default_rng(11)
comps = ["fx", "fy", "fz", "mx", "my", "mz"]
cols = [f"f{b}_{c}" for b in range(1, n + 1) for c in comps]
cols += [f"tau{i}" for i in range(1, n + 1)] + [f"qdd{i}" for i in range(1, n + 1)]
for name in ("dtau_dq", "dtau_dv", "dqdd_dq", "dqdd_dv"):
    cols += [f"{name}{i}_{j}" for i in range(1, n + 1) for j in range(1, n + 1)]
print(",".join(cols))
for row in states:
    q, v, a, tau = (row[k * n:(k + 1) * n] for k in range(4))
    forces = rng.uniform(-5.0, 5.0, (n, 6))
    fext = pin.StdVec_Force()
    fext.append(pin.Force.Zero())
    for f in forces:
        fext.append(pin.Force(f))
    out = [*forces.ravel(), *pin.rnea(model, data, q, v, a, fext), *pin.aba(model, data, q, v, tau, fext)]
    dq, dv, _ = pin.computeRNEADerivatives(model, data, q, v, a, fext)
    out += [*dq.ravel(), *dv.ravel()]
    dq, dv, _ = pin.computeABADerivatives(model, data, q, v, tau, fext)
    out += [*dq.ravel(), *dv.ravel()]
    print(",".join("%.17g" % float(x) for x in out))
PY
}

urdf_of() {
  case " ${SYNTHETIC[*]} " in
    *" $1 "*) echo "$OUT/urdf/$1.urdf" ;;
    *) echo "models/urdf/$1.urdf" ;;
  esac
}

for robot in "${ROBOTS[@]}" "${SYNTHETIC[@]}"; do
  urdf="$(urdf_of "$robot")"
  [ -f "$urdf" ] || { echo "error: $urdf is missing" >&2; exit 1; }
  # The bundled copy must be the anchors' file (the one the oracle was validated on).
  if [ -f "$ANCHORS/urdf/$robot.urdf" ] && ! cmp -s "$urdf" "$ANCHORS/urdf/$robot.urdf"; then
    echo "error: $urdf differs from $ANCHORS/urdf/$robot.urdf" >&2
    exit 1
  fi
  d="$TMP/$robot"
  mkdir -p "$d"
  echo "$robot: states, joints, bodies, rnea, aba, crba, gravity, coriolis, energy, derivatives" >&2
  "$ORACLE" random-states --urdf "$urdf" --n "$N" --seed "$SEED" --out "$d/states.csv"
  "$ORACLE" joints --urdf "$urdf" > "$d/joints.txt"
  dump_bodies "$urdf" > "$d/bodies.csv"
  for algo in rnea aba crba gravity coriolis energy; do
    "$ORACLE" "$algo" --urdf "$urdf" --in "$d/states.csv" --out "$d/$algo.csv"
  done
  # Frames: the list, then pose, Jacobian and J̇ of the chosen frames on the first states.
  echo "$robot: frames" >&2
  "$ORACLE" frames --urdf "$urdf" > "$d/frames.csv"
  head -n "$((FRAME_STATES + 1))" "$d/states.csv" > "$TMP/$robot.frame-states.csv"
  mkdir -p "$d/frame"
  frames_var="FRAMES_${robot}[@]"
  for frame in "${!frames_var}"; do
    "$ORACLE" frame --urdf "$urdf" --frame "$frame" --in "$TMP/$robot.frame-states.csv" --out "$d/frame/$frame.csv"
  done
  rm "$TMP/$robot.frame-states.csv"
  head -n "$((DERIV_STATES + 1))" "$d/states.csv" > "$TMP/$robot.deriv-states.csv"
  for algo in rnea-derivatives aba-derivatives; do
    "$ORACLE" "$algo" --urdf "$urdf" --in "$TMP/$robot.deriv-states.csv" --out "$d/${algo//-/_}.csv"
  done
  rm "$TMP/$robot.deriv-states.csv"
done

# The joint-torque regressor (n x 10n per state: the first $NREG states only) and the model's
# dynamic parameters pi, which `oracle.sh regressor` prints to stderr as `# pi=v1,v2,...`.
for robot in "${ROBOTS[@]}" "${SYNTHETIC[@]}"; do
  urdf="$(urdf_of "$robot")"
  d="$TMP/$robot"
  echo "$robot: regressor, parameters" >&2
  head -n "$((NREG + 1))" "$d/states.csv" > "$TMP/regressor-states.csv"
  "$ORACLE" regressor --urdf "$urdf" --in "$TMP/regressor-states.csv" --out "$d/regressor.csv" 2> "$TMP/regressor.err" \
    || { cat "$TMP/regressor.err" >&2; exit 1; }
  pi="$(sed -n 's/^# pi=//p' "$TMP/regressor.err")"
  [ -n "$pi" ] || { echo "error: no '# pi=' line from oracle.sh regressor for $robot" >&2; exit 1; }
  count="$(echo "$pi" | tr ',' '\n' | wc -l)"
  { seq -s, -f 'pi%g' 1 "$count"; echo "$pi"; } > "$d/parameters.csv"
done
rm -f "$TMP/regressor-states.csv" "$TMP/regressor.err"

for robot in "${FEXT_ROBOTS[@]}"; do
  echo "$robot: external forces" >&2
  dump_fext "$(urdf_of "$robot")" "$TMP/$robot/states.csv" "$NFEXT" > "$TMP/$robot/fext.csv"
done

{
  echo "# Pinocchio golden fixtures"
  echo
  echo "Generated by \`scripts/make-pinocchio-fixtures.sh\` (run from the workspace root) with"
  echo "**Pinocchio $PIN_VERSION** (PyPI wheel \`pin\`, numpy $NUMPY_VERSION) through the oracle of"
  echo "\`../shared/anchors\` (\`oracle.sh\`, see its README.md for every convention: fixed base,"
  echo "gravity (0, 0, -9.81), Pinocchio's joint order, one angle per continuous joint, mimic ignored,"
  echo "fixed joints merged). Do not edit by hand; rerun the script instead."
  echo
  echo "For each robot \`R\` (the URDF is \`models/urdf/R.urdf\`, or \`urdf/R.urdf\` here for the"
  echo "synthetic test robots: ${SYNTHETIC[*]}; \`dual_panda.urdf\`, two Panda arms on a revolute torso, 19 DOF,"
  echo "is generated by \`scripts/make-dual-panda.py\` from \`panda.urdf\`), the exact commands were:"
  echo
  echo '```sh'
  echo "A=../shared/anchors; U=models/urdf/R.urdf; D=$OUT/R"
  echo "\$A/oracle.sh random-states --urdf \$U --n $N --seed $SEED --out \$D/states.csv"
  echo "\$A/oracle.sh joints --urdf \$U > \$D/joints.txt"
  echo "for a in rnea aba crba gravity coriolis energy; do"
  echo "  \$A/oracle.sh \$a --urdf \$U --in \$D/states.csv --out \$D/\$a.csv"
  echo "done"
  echo "\$A/oracle.sh frames --urdf \$U > \$D/frames.csv"
  echo "head -n $((FRAME_STATES + 1)) \$D/states.csv > S.csv   # the first $FRAME_STATES states"
  echo "for f in FRAMES; do \$A/oracle.sh frame --urdf \$U --frame \$f --in S.csv --out \$D/frame/\$f.csv; done"
  echo "head -n $((DERIV_STATES + 1)) \$D/states.csv > S.csv   # the first $DERIV_STATES states"
  echo "for a in rnea-derivatives aba-derivatives; do"
  echo "  \$A/oracle.sh \$a --urdf \$U --in S.csv --out \$D/\${a//-/_}.csv"
  echo "done"
  echo "head -n $((NREG + 1)) \$D/states.csv > first.csv"
  echo "\$A/oracle.sh regressor --urdf \$U --in first.csv --out \$D/regressor.csv   # stderr: # pi=..."
  echo '```'
  echo
  echo "and \`bodies.csv\` (and, for ${FEXT_ROBOTS[*]}, \`fext.csv\`) is printed by a short script run with"
  echo "the oracle's python (see \`dump_bodies\` and \`dump_fext\` in the generator) from"
  echo "\`pinocchio.buildModelFromUrdf(U)\`."
  echo
  echo "| file | columns |"
  echo "|---|---|"
  echo "| \`states.csv\` | \`q1..qn, qd1..qdn, qdd1..qddn, tau1..taun\` ($N random states, seed $SEED; tau is an independent input for aba) |"
  echo "| \`rnea.csv\` | \`tau1..taun\` = rnea(q, qd, qdd) |"
  echo "| \`aba.csv\` | \`qdd1..qddn\` = aba(q, qd, tau) |"
  echo "| \`crba.csv\` | \`m1_1..mn_n\`, full symmetric M(q), row-major |"
  echo "| \`gravity.csv\` | \`tau1..taun\` = g(q) |"
  echo "| \`coriolis.csv\` | \`c1_1..cn_n\`, Pinocchio's Coriolis matrix C(q, qd), row-major (only C·qd is unique) |"
  echo "| \`energy.csv\` | \`kinetic,potential\` |"
  echo "| \`rnea_derivatives.csv\` | \`dtau_dq1_1..dtau_dqn_n\`, \`dtau_dv1_1..dtau_dvn_n\`: Pinocchio's computeRNEADerivatives at (q, qd, qdd) of the first $DERIV_STATES states, row-major, entry i_j = ∂tau_i/∂x_j |"
  echo "| \`aba_derivatives.csv\` | \`dqdd_dq1_1..\`, \`dqdd_dv1_1..\`, \`minv1_1..\`: computeABADerivatives at (q, qd, tau) of the first $DERIV_STATES states, row-major, entry i_j = ∂qdd_i/∂x_j; minv = M⁻¹ |"
  echo "| \`joints.txt\` | output of \`oracle.sh joints\`: Pinocchio's joint order, types, parents, limits |"
  echo "| \`frames.csv\` | \`name,parent_joint,type\`: every Pinocchio frame (\`universe\` first), its parent joint and type (BODY, JOINT, FIXED_JOINT) |"
  echo "| \`frame/F.csv\` | \`x,y,z, r1_1..r3_3, j1_1..j6_n, jd1_1..jd6_n\` on the first $FRAME_STATES states: world position and rotation (row-major) of frame F, its Jacobian (rows vx, vy, vz, wx, wy, wz; LOCAL_WORLD_ALIGNED) and J̇(q, qd), row-major |"
  echo "| \`regressor.csv\` | \`y1_1..yn_10n\`, computeJointTorqueRegressor Y(q, qd, qdd), row-major n x 10n (body b's parameters at columns 10(b-1)+1..10b), first $NREG states of \`states.csv\` |"
  echo "| \`parameters.csv\` | \`pi1..pi10n\`: the dynamic parameters [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] of each body (body frame, tensor about its origin), tau = Y pi |"
  echo "| \`fext.csv\` | \`f1_fx..fn_mz\` random external forces (seed 11, uniform in [-5, 5]; body b's force and moment in its joint frame), then \`tau1..taun\` = rnea(q, qd, qdd, fext), \`qdd1..qddn\` = aba(q, qd, tau, fext), \`dtau_dq..\`, \`dtau_dv..\` (computeRNEADerivatives with fext), \`dqdd_dq..\`, \`dqdd_dv..\` (computeABADerivatives with fext), row-major, on the first $NFEXT states (${FEXT_ROBOTS[*]}) |"
  echo "| \`bodies.csv\` | \`joint, mass, cx..cz, ixx, iyy, izz, ixy, iyz, ixz, px..pz, r11..r33\`: per joint, Pinocchio's body inertia (com and tensor about the com, in the body frame) and the joint placement in the parent body frame |"
  echo
  echo "Values are printed with \`%.17g\` (exact f64 round trip). Robots and sizes:"
  echo
  echo "| robot | n (nv) | sha256 of the URDF | frames with \`frame/\` fixtures |"
  echo "|---|---:|---|---|"
  for robot in "${ROBOTS[@]}" "${SYNTHETIC[@]}"; do
    nv="$(sed -n 's/.* nv=\([0-9]*\) .*/\1/p' "$TMP/$robot/joints.txt")"
    sha="$(sha256sum "$(urdf_of "$robot")" | cut -d' ' -f1)"
    frames_var="FRAMES_${robot}[@]"
    echo "| $robot | $nv | $sha | ${!frames_var} |"
  done
} > "$TMP/README.md"

for robot in "${ROBOTS[@]}" "${SYNTHETIC[@]}"; do
  rm -rf "${OUT:?}/$robot"
  mv "$TMP/$robot" "$OUT/$robot"
done
mv "$TMP/README.md" "$OUT/README.md"
echo "wrote $OUT ($(du -sh "$OUT" | cut -f1))" >&2
