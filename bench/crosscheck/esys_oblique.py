# Run by ESyS-Particle (mpirun -np 2 esysparticle esys_oblique.py CASE.json OUT.json): two
# equal rotating spheres in an oblique frictional impact under ESyS-Particle's RotFriction
# interaction (linear normal spring, incremental tangential spring, Coulomb cap; no dashpot),
# the spheres' states after the impact into OUT.json. The case file is that of
# two_sphere_case.py, which writes the same two spheres for gouge-dem.
import json
import sys

from esys.lsm import LsmMpi, RotFrictionPrms, RotSphere
from esys.lsm.util import BoundingBox, Vec3

case = json.load(open(sys.argv[1]))
r, m, gap, vn, vt = case["radius"], case["mass"], case["gap"], case["vn"], case["vt"]
sim = LsmMpi(numWorkerProcesses=1, mpiDimList=[1, 1, 1])
sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * r, verletDist=0.2 * r)
sim.setTimeStepSize(case["dt"])
sim.setNumTimeSteps(case["steps"])
sim.setSpatialDomain(BoundingBox(Vec3(-10, -10, -10), Vec3(10, 10, 10)))
# Offset along y so that the line of centres is along x when the surfaces touch.
offset = vt * gap / vn
for pid, sign in ((0, -1.0), (1, 1.0)):
    sphere = RotSphere(id=pid, posn=Vec3(sign * (r + gap), sign * offset, 0.0), radius=r, mass=m)
    sphere.setLinearVelocity(Vec3(-sign * vn, -sign * vt, 0.0))
    sim.createParticle(sphere)
# scaling=False: normalK and shearK are the spring constants themselves.
sim.createInteractionGroup(RotFrictionPrms(name="friction", normalK=case["kn"], dynamicMu=case["mu"],
                                           staticMu=case["mu"], shearK=case["kt"], scaling=False))
# runTimeStep() rather than run(): after run() the workers are gone and the state cannot be read.
for _ in range(case["steps"]):
    sim.runTimeStep()
states = {str(p.getId()): {"velocity": list(p.getVelocity()), "spin": list(p.getAngularVelocity())}
          for p in sim.getParticleList()}
json.dump(states, open(sys.argv[2], "w"))
sim.exit()
