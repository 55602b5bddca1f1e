# Step timing, sourced by .ci/run and scripts/test.sh (one copy): `step NAME
# COMMAND...` runs COMMAND as one timed step; the table of step times is
# printed at exit, also when a step fails. A step's COMMAND may set `note`
# to say what it did (shown in the table instead of "ok").
#
# The sourcing script sets `steps_title` (the table's heading) and may add
# its own clean-up to `steps_on_exit_hooks` (functions run after the table).

step_names=()
step_times=()
step_results=()
current_step=""
step_start=0
note=""
steps_title=${steps_title:-step times}
steps_on_exit_hooks=()

now_us() {
  if [ -n "${EPOCHREALTIME:-}" ]; then
    echo "${EPOCHREALTIME//[.,]/}"
  else
    echo $(($(date +%s%N) / 1000))
  fi
}

step() {
  current_step=$1
  shift
  note=""
  echo "==> $current_step"
  step_start=$(now_us)
  "$@"
  end_step "${note:-ok}"
}

end_step() {
  local us=$(($(now_us) - step_start))
  step_names+=("$current_step")
  step_times+=("$(printf '%d:%02d.%d' $((us / 60000000)) $((us / 1000000 % 60)) $((us / 100000 % 10)))")
  step_results+=("$1")
  current_step=""
}

steps_on_exit() {
  local rc=$?
  trap - EXIT
  if [ -n "$current_step" ]; then
    end_step "FAILED (exit $rc)"
  fi
  if [ ${#step_names[@]} -gt 0 ]; then
    echo
    echo "$steps_title"
    printf '  %-40s %9s  %s\n' step "time" result
    local i
    for i in "${!step_names[@]}"; do
      printf '  %-40s %9s  %s\n' "${step_names[$i]}" "${step_times[$i]}" "${step_results[$i]}"
    done
  fi
  local hook
  for hook in "${steps_on_exit_hooks[@]}"; do
    "$hook"
  done
  exit "$rc"
}
trap steps_on_exit EXIT
