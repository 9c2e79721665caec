"""For granrheo's scripts run as `python3 SCRIPT` by hand: if this Python lacks what the script
needs (h5py, matplotlib, numpy), run the script again with the Python that granrheo-python
chooses (the one place that decides, beside this file), instead of failing."""
import importlib.util
import os
import sys

LAUNCHER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "granrheo-python")


def require(*modules):
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if not missing:
        return
    if os.environ.get("GRANRHEO_PYTHON_CHOSEN"):
        sys.exit("%s: %s missing in %s: apt-get install python3-h5py python3-matplotlib, or set "
                 "GRANRHEO_PYTHON" % (os.path.basename(sys.argv[0]), ", ".join(missing), sys.executable))
    os.execv("/bin/bash", ["bash", LAUNCHER, os.path.abspath(sys.argv[0])] + sys.argv[1:])
