"""All the outputs of a plot script appear together or not at all, the make target last.

    from atomic_outputs import Outputs

    with Outputs(target="fig.png") as out:      # the file make asks for
        out.savefig(fig, "fig.pdf")             # under a temporary name beside fig.pdf
        out.savefig(fig, "fig.png", dpi=150)
        shutil.copyfile(src, out.part("a.h5"))  # out.part: the temporary name itself
        with out.open("fig.csv") as f:          # the same, opened for writing text
            f.write(...)
        out.discard("fig-old.csv")              # an output of an earlier run this one does not write

Every output is written under a temporary name in its own folder (FILE.part-PID). When the block ends normally they are
renamed into place in the order they were named, the target last, so that make never sees a new
target beside missing or stale companions; a rename fails only if the disk changes under us,
and then the target is not renamed either and make reruns the rule. When the block ends by an
exception (a full disk, a directory where an output should be, Ctrl-C, SIGTERM) every temporary
file is removed, the outputs of an earlier run are left as they were, and an OSError becomes one
line on stderr and exit status 1 (SIGINT 130, SIGTERM 143).

An output that exists and is not a regular file (a directory, a fifo, /dev/null) is refused
when it is named (or given to out.check before any work), and again before the renames.
"""
import errno
import os
import signal
import sys


def _program():
    return os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "python"


def _mount_of(path):
    p = os.path.dirname(os.path.abspath(path))
    while not os.path.ismount(p):
        p = os.path.dirname(p)
    return p


class Outputs:
    def __init__(self, target, program=None):
        self.program = program or _program()
        self.target = target
        self.finals = []  # final paths, in the order named
        self.parts = {}  # final path -> temporary path, while it exists
        self.named = {}  # every final path -> temporary path (for messages)
        self.stale = []  # final paths to remove on success
        self._previous_sigterm = None

    # Naming outputs.
    def part(self, path, keep_extension=False):
        """The temporary name to write `path` under (named once; the same name again after):
        PATH.part-PID, which no pattern such as event*.h5 or *.png matches; with keep_extension
        (a writer that infers the format from the name), the hidden .NAME.part-PID.EXT."""
        if path in self.parts:
            return self.parts[path]
        self._check_destination(path)
        if keep_extension:
            folder, name = os.path.split(path)
            part = os.path.join(folder, f".{name}.part-{os.getpid()}{os.path.splitext(name)[1]}")
        else:
            part = f"{path}.part-{os.getpid()}"
        self.finals.append(path)
        self.parts[path] = self.named[path] = part
        return part

    def savefig(self, fig, path, **options):
        """fig.savefig to `path`'s temporary name, in the format `path`'s extension names."""
        fig.savefig(self.part(path), format=os.path.splitext(path)[1].lstrip(".") or None, **options)

    def open(self, path, mode="w"):
        """`path`'s temporary file, opened for writing."""
        return open(self.part(path), mode)

    def discard(self, path):
        """An output of an earlier run that this run does not write: removed when the others are
        renamed into place (before the target), so no stale companion stays beside a new target."""
        if path not in self.stale:
            self.stale.append(path)

    def check(self, *paths):
        """Refuses, before any work, outputs that exist and are not regular files."""
        for path in paths:
            self._check_destination(path)

    def _check_destination(self, path):
        if os.path.lexists(path) and not os.path.isfile(path):
            self._fail(f"{path}: exists and is not a regular file; it is not written over")
        folder = os.path.dirname(path) or "."
        if not os.path.isdir(folder):
            self._fail(f"{path}: no folder {folder}")

    # The block.
    def __enter__(self):
        def on_sigterm(signum, frame):
            raise SystemExit(128 + signum)

        try:
            self._previous_sigterm = signal.signal(signal.SIGTERM, on_sigterm)
        except ValueError:  # not the main thread
            self._previous_sigterm = None
        return self

    def __exit__(self, kind, value, tb):
        try:
            if kind is None:
                try:
                    self._publish()
                except BaseException as err:
                    self._remove_parts()
                    self._report(type(err), err)
                    raise
                return False
            self._remove_parts()
            return self._report(kind, value)
        finally:
            if self._previous_sigterm is not None:
                signal.signal(signal.SIGTERM, self._previous_sigterm)

    def _publish(self):
        if self.target not in self.parts:
            raise RuntimeError(f"{self.target}: the target was never written")
        order = [p for p in self.finals if p != self.target] + [self.target]
        for path in order:  # fail before renaming anything if something is in the way now
            self._check_destination(path)
        for path in order[:-1]:
            os.replace(self.parts.pop(path), path)
        for path in self.stale:
            if path not in self.finals and os.path.lexists(path):
                os.remove(path)
        os.replace(self.parts.pop(self.target), self.target)

    def _remove_parts(self):
        for part in self.parts.values():
            try:
                os.remove(part)
            except OSError:
                pass
        self.parts.clear()

    def _final_name(self, filename):
        for final, part in self.named.items():
            if filename in (part, os.path.abspath(part)):
                return final
        # matplotlib writes through a file object: its errors name no file. The output being
        # written is the one named last.
        return filename or (self.finals[-1] if self.finals else None)

    def _report(self, kind, value):
        """Turns the exception into a one-line message and an exit status (returns False to
        let anything else propagate unchanged)."""
        if issubclass(kind, KeyboardInterrupt):
            raise SystemExit(130)
        if issubclass(kind, OSError):
            name = self._final_name(getattr(value, "filename", None))
            if value.errno == errno.ENOSPC:
                self._fail(f"no space left on {_mount_of(name or self.target)} while writing {name or self.target}")
            what = value.strerror or str(value)
            self._fail(f"{name}: {what}" if name else f"while writing {self.target}: {what}")
        return False

    def _fail(self, message):
        self._remove_parts()
        print(f"{self.program}: error: {message}", file=sys.stderr)
        raise SystemExit(1)
