# Generates the Python module of one dynamic_reconfigure `.cfg` (its `<Name>Config.py`) into
# `<out>/`, as catkin's build would: `generate_config.py <file.cfg> <out>`.
#
# Debian's python3-dynamic-reconfigure ships the generator (parameter_generator_catkin) but not
# its templates, and `generate` also writes C++ headers and docs from them. So this runs the .cfg
# with `generate` writing only the Python module, in the shape dynamic_reconfigure.server reads
# (`config_description`, and the `min`, `max`, `defaults`, `level`, `type` of each parameter).

import os
import sys

from dynamic_reconfigure import parameter_generator_catkin as catkin

MODULE = """# Generated from {cfg} by Embody's test (dynamic_reconfigure's generator, Python only).
from dynamic_reconfigure.encoding import extract_params

inf = float('inf')

config_description = {description!r}

min = {{}}
max = {{}}
defaults = {{}}
level = {{}}
type = {{}}
all_level = 0

for param in extract_params(config_description):
    min[param['name']] = param['min']
    max[param['name']] = param['max']
    defaults[param['name']] = param['default']
    level[param['name']] = param['level']
    type[param['name']] = param['type']
    all_level = all_level | param['level']
"""


def generate_python(self, pkgname, nodename, name):
    description = self.replace_infinity(self.group.to_dict())
    path = os.path.join(self.py_gen_dir, name + "Config.py")
    with open(path, "w") as f:
        f.write(MODULE.format(cfg=os.path.basename(cfg), description=description))
        for const in self.constants:
            f.write("%s_%s = %r\n" % (name, const["name"], const["value"]))
    open(os.path.join(self.py_gen_dir, "__init__.py"), "a").close()
    return 0


cfg, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
catkin.ParameterGenerator.generate = generate_python
# The generator reads its folders from argv: (templates, binary, C++, Python).
sys.argv = [cfg, out, out, out, out]
with open(cfg) as f:
    code = compile(f.read(), cfg, "exec")
try:
    exec(code, {"__name__": "__main__", "__file__": cfg})
except SystemExit as e:
    if e.code:
        raise
