# Sourced by the command-line tests (not a test itself).
# edit SOURCE TARGET PYTHON-STATEMENTS: copies SOURCE to TARGET and runs the statements with
# the file open as f (h5py, mode r+) and numpy as np.
edit() {
  cp "$1" "$2"
  "$PYTHON" -c "
import h5py, numpy as np
with h5py.File('$2', 'r+') as f:
$(printf '%s\n' "$3" | sed 's/^/    /')
" || { echo "cannot prepare $2"; exit 1; }
}
