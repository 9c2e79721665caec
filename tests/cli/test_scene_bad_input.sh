#!/usr/bin/env bash
# `granrheo run SCENE.toml [--set key=value ...]` rejects bad scenes and overrides before it
# simulates anything: exit status 2, exactly one line on stderr ("granrheo: input error: ...")
# that names the file and the key, and no output file (nor a temporary one) left behind.
# Prints "N passed, N failed".
set -u
bin=$(realpath "$1")   # the runs below start in a scratch directory
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/out" "$tmp/work"
passed=0 failed=0

# scene NAME TEXT: writes $tmp/NAME.toml, TEXT after a first line that sends the result into
# $tmp/out (a dotted key, so TEXT may still start with top-level keys; TEXT has no [output]).
scene() {
  printf 'output.file = "%s"\n%b\n' "$tmp/out/$1.h5" "$2" > "$tmp/$1.toml"
}

# expect SCENE_PATH "FRAGMENT" [ARGS...]: runs granrheo run SCENE_PATH ARGS from $tmp/work.
expect() {
  local path="$1" fragment="$2" err rc lines left why=""
  shift 2
  err=$(cd "$tmp/work" && "$bin" run "$path" "$@" 2>&1 >/dev/null); rc=$?
  lines=$(printf '%s' "$err" | grep -c '')
  [[ $rc -eq 2 ]] || why+=" exit status $rc, expected 2;"
  [[ $lines -eq 1 ]] || why+=" $lines lines on stderr, expected 1;"
  [[ "$err" == "granrheo: input error: "* ]] || why+=" no 'granrheo: input error: ' prefix;"
  [[ "$err" == *"$(basename "$path")"* ]] || why+=" the file is not named;"
  [[ "$err" == *"$fragment"* ]] || why+=" no '$fragment';"
  left=$(find "$tmp/out" "$tmp/work" -mindepth 1 | tr '\n' ' ')
  if [[ -n "$left" ]]; then
    why+=" files left behind: $left;"
    find "$tmp/out" "$tmp/work" -mindepth 1 -delete
  fi
  if [[ -z "$why" ]]; then passed=$((passed + 1))
  else failed=$((failed + 1)); echo "FAILED: granrheo run $path $* ->$why stderr: $err"; fi
}

# Unknown keys, with the closest known key as suggestion.
scene typo '[drive]\npressur = 1000'
expect "$tmp/typo.toml" "drive.pressur is not a known key (did you mean drive.pressure?)"
scene table '[grain]\ndiameter = 1e-3'
expect "$tmp/table.toml" "grain is not a known table (did you mean grains?)"
scene nested '[drive.servo]\nintegrater = "bdf"'
expect "$tmp/nested.toml" "drive.servo.integrater is not a known key (did you mean drive.servo.integrator?)"

# Wrong types.
scene type '[friction]\nmu = "high"'
expect "$tmp/type.toml" 'friction.mu = "high" has the wrong type: expected a number'
scene integer 'seed = 1.5'
expect "$tmp/integer.toml" "seed = 1.5 has the wrong type: expected an integer"

# Out of range.
scene range '[run]\nstrain = -3'
expect "$tmp/range.toml" "run.strain = -3 is out of range: allowed > 0"
scene restitution '[material]\nrestitution = 1.5'
expect "$tmp/restitution.toml" "material.restitution = 1.5 is out of range: allowed in (0, 1]"
scene law '[friction]\nlaw = "glue"'
expect "$tmp/law.toml" 'friction.law = "glue" is not a known friction law: allowed none, coulomb, tanh, step'

# Files that cannot be read or parsed.
expect "$tmp/missing.toml" "missing.toml: cannot read the file (No such file or directory)"
mkdir -p "$tmp/folder.toml"
expect "$tmp/folder.toml" "cannot read the file"
scene syntax '[run]\nstrain = = 3'
expect "$tmp/syntax.toml" "syntax.toml:3:"

# Contradictory drive settings.
scene rates '[drive]\ninertial_number = 0.1\nshear_rate = 10'
expect "$tmp/rates.toml" "drive.inertial_number and drive.shear_rate both set the shear rate: give only one"
scene volume_pressure '[drive]\nmode = "volume"\npressure = 500\nshear_rate = 1'
expect "$tmp/volume_pressure.toml" 'drive.pressure = 500 contradicts drive.mode = "volume"'
scene volume_inertial '[drive]\nmode = "volume"\ninertial_number = 0.01'
expect "$tmp/volume_inertial.toml" 'drive.inertial_number = 0.01 contradicts drive.mode = "volume"'
scene pressure_phi '[drive]\nvolume_fraction = 0.58'
expect "$tmp/pressure_phi.toml" 'drive.volume_fraction = 0.58 contradicts drive.mode = "pressure"'
scene volume_servo '[drive]\nmode = "volume"\nshear_rate = 1\n[drive.servo]\nmass_ratio = 2'
expect "$tmp/volume_servo.toml" '[drive.servo] contradicts drive.mode = "volume"'
# Speed-dependent friction: its keys only with their law, complete, and mu_p >= 0.
scene speed_orphan '[friction]\nspeed_a = 0.1'
expect "$tmp/speed_orphan.toml" 'friction.speed_a = 0.1 contradicts friction.speed_law = "none" (the default)'
scene speed_log_half '[friction]\nspeed_law = "log"\nspeed_a = 0.1'
expect "$tmp/speed_log_half.toml" 'friction.speed_law = "log" needs friction.speed_a [-] and friction.speed_v0 [m/s]'
scene speed_negative '[friction]\nspeed_law = "log"\nspeed_a = -0.5\nspeed_v0 = 0.001'
expect "$tmp/speed_negative.toml" 'makes the speed factor -3.6'
scene speed_table '[friction]\nspeed_law = "table"\nspeed_table_v = [0, 0.1, 0.05]\nspeed_table_value = [1, 1, 1]'
expect "$tmp/speed_table.toml" 'friction.speed_table_v[2] = 0.05 is invalid'
scene speed_none '[friction]\nlaw = "none"\nspeed_law = "log"\nspeed_a = 0.1\nspeed_v0 = 0.01'
expect "$tmp/speed_none.toml" 'contradicts friction.law = "none"'
scene table2d_short '[friction]\nlaw = "table2d"\ntable_forces = [0, 1]\ntable_speeds = [0, 0.1]\ntable_mu = [[0.2, 0.3], [0.4]]'
expect "$tmp/table2d_short.toml" 'friction.table_mu[1] entries = 1 is invalid: allowed one per speed (2)'
scene table2d_rigid '[drive]\nmode = "volume"\nshear_rate = 10\n[friction]\nlaw = "table2d"\ntable_forces = [0, 1]\ntable_speeds = [0, 0.1]\ntable_mu = [[0.2, 0.3], [0.4, 0.5]]\n[engine]\nkind = "rigid"'
expect "$tmp/table2d_rigid.toml" 'engine.kind = "rigid" does not offer friction.law = "table2d": it supports "none", "coulomb", "tanh", "step", "table"; engine.kind = "soft" or "auto" does'
# What an engine's capability row excludes is refused when the scene is read: by run, by
# run --estimate, and by a sweep before any point runs.
scene rigid_pressure '[engine]\nkind = "rigid"'
expect "$tmp/rigid_pressure.toml" 'engine.kind = "rigid" does not offer imposed pressure on plates (drive.mode = "pressure"): it supports imposed volume between plates'
expect "$tmp/rigid_pressure.toml" 'engine.kind = "soft" or "contact_dynamics" or "auto" does' --estimate
scene rigid_contacts 'output.snapshot_strain = 1\noutput.snapshot_contacts = true\n[drive]\nmode = "volume"\nshear_rate = 10\n[engine]\nkind = "rigid"'
expect "$tmp/rigid_contacts.toml" 'engine.kind = "rigid" has no lasting contacts: output.snapshot_contacts = true is not offered'
# Imposed shear stress: its starting rate is required, and only there; soft engine, plates.
scene stress_no_start '[drive]\nmode = "volume"\nshear_stress = 10'
expect "$tmp/stress_no_start.toml" "drive.shear_stress = 10 needs drive.initial_shear_rate [1/s]"
scene start_no_stress '[drive]\nmode = "volume"\nshear_rate = 10\ninitial_shear_rate = 5'
expect "$tmp/start_no_stress.toml" "drive.initial_shear_rate = 5 is used only with drive.shear_stress"
scene stress_two '[drive]\nmode = "volume"\nshear_rate = 10\nshear_stress = 5\ninitial_shear_rate = 5'
expect "$tmp/stress_two.toml" "drive.shear_rate and drive.shear_stress both set the shear rate: give only one"
scene stress_negative '[drive]\nmode = "volume"\nshear_stress = -3\ninitial_shear_rate = 5'
expect "$tmp/stress_negative.toml" "drive.shear_stress = -3 is out of range: allowed > 0"
scene stress_rigid '[drive]\nmode = "volume"\nshear_stress = 3\ninitial_shear_rate = 5\n[engine]\nkind = "rigid"'
expect "$tmp/stress_rigid.toml" 'engine.kind = "rigid" does not offer imposed shear stress on the top plate (drive.shear_stress)'
scene stress_damping '[drive]\nmode = "volume"\nshear_stress = 3\ninitial_shear_rate = 5\n[drive.servo]\ndamping_ratio = 0.5'
expect "$tmp/stress_damping.toml" "drive.servo.damping_ratio damps the plate's vertical motion"
scene volume_rate '[drive]\nmode = "volume"\nvolume_fraction = 0.58'
expect "$tmp/volume_rate.toml" 'drive.mode = "volume" needs a shear rate'
scene tanh_mu '[friction]\nlaw = "tanh"\nmu = 0.5\ncritical_force = 1e-3'
expect "$tmp/tanh_mu.toml" 'friction.mu = 0.5 contradicts friction.law = "tanh"'

# Bad --set overrides (on a scene that is fine by itself).
scene good '[run]\nstrain = 1'
expect "$tmp/good.toml" '(--set run.strain=abc): run.strain = "abc" has the wrong type: expected a number' \
  --set run.strain=abc
expect "$tmp/good.toml" "(--set run.strian=3): run.strian is not a known key (did you mean run.strain?)" \
  --set run.strian=3
expect "$tmp/good.toml" "(--set run.strain=-1): run.strain = -1 is out of range: allowed > 0" \
  --set seed=4 --set run.strain=-1
expect "$tmp/good.toml" '--set "runstrain" is malformed' --set runstrain
expect "$tmp/good.toml" "(--set drive.shear_rate=5): drive.inertial_number and drive.shear_rate both set" \
  --set drive.inertial_number=0.1 --set drive.shear_rate=5
expect "$tmp/good.toml" "(--set drive.mode=volume): drive.mode = \"volume\" needs a shear rate" \
  --set drive.mode=volume

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
