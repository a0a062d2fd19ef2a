# Installs the Debian packages the build needs (as root), or prints the one line to run.
DEB_PACKAGES := g++ make bc libeigen3-dev libhdf5-dev libboost-program-options-dev libgtest-dev \
                hdf5-tools python3-h5py python3-numpy python3-matplotlib
DEPS_STAMP := build/.deps-ok

# install_missing PACKAGES: installs the missing ones when root, else prints the one line to run.
# Shared by every target that needs packages (deps here, fuzz-deps, viz-deps, mda-deps).
define install_missing
	@missing=$$(for p in $(1); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing: $$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null || exit 1; \
	  else \
	    echo "missing Debian packages; run: sudo apt-get install -y $$missing"; exit 1; \
	  fi; \
	fi
endef

deps: $(DEPS_STAMP)
$(DEPS_STAMP): mk/deps.mk
	$(call install_missing,$(DEB_PACKAGES))
	@mkdir -p build && touch $@
