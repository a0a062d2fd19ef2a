#!/usr/bin/env bash
# in_job.sh COMMAND...: the inside of one Slurm job of check_slurm.sh. Appends the job and step
# IDs and the node to $JOB_RECORD, then becomes COMMAND; outside a Slurm job it refuses, so a
# run that bypassed Slurm fails the check instead of passing it.
set -euo pipefail
: "${JOB_RECORD:?JOB_RECORD not set}"
if [ -z "${SLURM_JOB_ID:-}" ]; then
  echo "in_job.sh: not inside a Slurm job (no SLURM_JOB_ID): $*" >&2
  exit 1
fi
# One short line per job, appended in one write, so that concurrent jobs do not interleave.
printf '%s %s %s %s\n' "$SLURM_JOB_ID" "${SLURM_STEP_ID:-?}" "${SLURMD_NODENAME:-?}" "$1" >>"$JOB_RECORD"
exec "$@"
