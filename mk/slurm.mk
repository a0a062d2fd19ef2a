# Proof that the triggering sweeps run on a real Slurm cluster: a private one-node cluster on
# this machine (its own munged, slurmctld and slurmd in a temporary folder), a reduced fig3a
# through `LAUNCH="srun -n1 -c1"` and the same sweep without Slurm, whose clock-advance tables
# must agree byte for byte. Its own target, not part of `make test` (installs slurm-wlm and
# munge; several minutes of CPU). tests/slurm/check_slurm.sh holds the logic.
SLURM_PACKAGES := slurm-wlm slurmctld slurmd slurm-client munge
SLURM_RUN      := runs/check-slurm

.PHONY: check-slurm slurm-deps
slurm-deps:
	$(call install_missing,$(SLURM_PACKAGES))

check-slurm: slurm-deps bin/perturb bin/probe-modulus bin/clock-advance tests/slurm/check_slurm.sh
# The script runs make itself; it is not handed $(MAKE), whose mention would make even
# `make -n check-slurm` run this recipe, cluster and all.
	PYTHON=$(PYTHON) $(SHELL) tests/slurm/check_slurm.sh $(SLURM_RUN)
