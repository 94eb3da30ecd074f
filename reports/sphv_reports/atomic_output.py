"""Atomic writes: every output is written to a temporary file in the destination
directory and renamed over the target only when complete, so a reader never
sees a half-written report (the Python counterpart of sphv::AtomicFile).

Outputs are staged: nothing is renamed until every output of a run has been
produced, so a failure part-way leaves the previous reports untouched.
"""
import os
import tempfile


class StagedOutputs:
    """Collects temporary files and renames them into place on commit()."""

    def __init__(self):
        self._pending = []  # (temp path, final path)

    def temp_path_for(self, final_path):
        """A new temporary file next to final_path (same filesystem, so rename is atomic)."""
        directory = os.path.dirname(os.path.abspath(final_path))
        os.makedirs(directory, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(final_path) + ".", suffix=".tmp",
                                   dir=directory)
        os.close(fd)
        self._pending.append((tmp, final_path))
        return tmp

    def write_text(self, final_path, text):
        tmp = self.temp_path_for(final_path)
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())

    def drop(self, tmp):
        """Forgets and deletes a temporary file that turned out not to be needed."""
        self._pending = [p for p in self._pending if p[0] != tmp]
        if os.path.exists(tmp):
            os.remove(tmp)

    def finals(self):
        return [final for _, final in self._pending]

    def commit(self):
        for tmp, final in self._pending:
            os.chmod(tmp, 0o644)
            os.replace(tmp, final)
        self._pending = []

    def discard(self):
        for tmp, _ in self._pending:
            try:
                os.remove(tmp)
            except FileNotFoundError:
                pass
        self._pending = []
