"""The type stubs (.pyi) name every public function, class and attribute of the module, so
that they do not drift from it."""
import ast
import inspect
import pathlib

import granrheo
from granrheo import meanfield, network


def stub_names(module):
    tree = ast.parse(pathlib.Path(module.__file__).with_suffix(".pyi").read_text())
    names, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.ClassDef):
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        if isinstance(node, ast.ImportFrom):
            names |= {a.asname or a.name for a in node.names}
    return names, members


def test_every_public_name_has_a_stub():
    for module in (granrheo, meanfield, network):
        names, members = stub_names(module)
        for name in module.__all__:
            assert name in names, f"{module.__name__}.{name} has no stub"
            obj = getattr(module, name)
            if inspect.isclass(obj) and name in members:
                public = {m for m in vars(obj) if not m.startswith("_")}
                missing = public - members[name]
                assert not missing, f"{module.__name__}.{name}: {sorted(missing)} not in the stub"
