# The state of a YADE oedometer run at one of its checkpoints, as polyoracle-state/1 (golden/README.md,
# "Engine states"), for `polyoracle audit`.
#
#     yade -n -x -j1 -f2 scripts/yade/checkpoint_state.py CHECKPOINT.tar STATE.json
#
# CHECKPOINT.tar is what scripts/yade/oedometer keeps between segments (OUT_PREFIX.checkpoint.tar:
# YADE's O.save of the scene and the script's checkpoint.json). The scene is loaded and one step
# is computed up to the end of its InteractionLoop; the state is exported there
# (scripts/yade/export_state.py: the bodies at the checkpoint's positions and the contacts YADE
# computed from them; the header's "step" is the checkpoint's). The step is not completed and
# nothing is written but STATE.json (atomically). The run's own PyRunners (the load, the breakage
# records) are not run: they do not change the contacts of that step.
#
# Shear forces: Law2_PolyhedraGeom_PolyhedraPhys_Volumetric keeps the shear force in one member of
# the functor, not per contact (golden/yade/README.md): each contact's shearForce is the one before
# it in the loop, rotated and projected onto its tangent plane, plus its own increment, capped.
# That member is the functor's, not an interaction's, so the first contacts of the loop after
# O.load may differ from an uninterrupted run's; on the paper's stage the shear statistics of the
# exported step and of the step after it agreed to four digits (docs/oedometer/paper-prep/README.md).
#
# Standard library only, besides YADE.

import builtins
import os
import shutil
import sys
import tarfile
import tempfile

# Under the YADE launcher __file__ is the launcher; sys.argv[0] is this script.
here = os.path.dirname(os.path.abspath(sys.argv[0]))
sys.path.insert(0, here)

import export_state  # noqa: E402
from yade import O, PyRunner  # noqa: E402


class StateError(Exception):
    pass


def main(argv):
    if len(argv) != 2:
        raise StateError("usage: yade -n -x -j1 -f2 scripts/yade/checkpoint_state.py CHECKPOINT.tar STATE.json")
    ckpt, out = argv
    if not os.path.isfile(ckpt):
        raise StateError("%s: no such file" % ckpt)
    work = tempfile.mkdtemp(prefix="polyoracle-yade-state-")
    try:
        try:
            with tarfile.open(ckpt) as tar:
                member = tar.getmember("checkpoint.yade.gz")
                if not member.isfile():
                    raise StateError("%s: checkpoint.yade.gz is not a regular file" % ckpt)
                with tar.extractfile(member) as src, open(os.path.join(work, "scene.yade.gz"), "wb") as dst:
                    shutil.copyfileobj(src, dst)
        except (tarfile.TarError, KeyError) as e:
            raise StateError("%s: not a checkpoint of scripts/yade/oedometer (%s)" % (ckpt, e))
        # The run's PyRunners call these (scripts/yade/oedometer.py); here they do nothing.
        builtins.oedo_load = builtins.oedo_before = builtins.oedo_after = lambda: None
        O.load(os.path.join(work, "scene.yade.gz"))
        step = int(O.iter)
        names = [e.__class__.__name__ for e in O.engines]
        if "InteractionLoop" not in names:
            raise StateError("%s: the scene has no InteractionLoop" % ckpt)
        loop = names.index("InteractionLoop")
        builtins.checkpoint_state_export = lambda: export_state.export_state(out)
        # Export right after the InteractionLoop; the engines after it are not run.
        O.engines = O.engines[:loop + 1] + [PyRunner(iterPeriod=1, command="checkpoint_state_export()")]
        O.run(1, True)
        print("checkpoint_state.py: %s: the state at step %d written to %s" % (ckpt, step, out))
    finally:
        shutil.rmtree(work, ignore_errors=True)


try:
    main(sys.argv[1:])
except StateError as e:
    sys.stderr.write("checkpoint_state.py: %s\n" % e)
    sys.exit(2)
sys.exit(0)
