"""PySPH side of the millsim / PySPH 3-D dam-break SPH throughput benchmark.

Case (SI units):

* closed tank x in [0, 1.0], y (up) in [0, 0.6], z in [0, 0.16]; gravity
  -9.80665 in y; wall particles 3 layers thick outside all six faces (edges
  and corners included), spacing dp, centres at -(k+0.5)dp / L+(k+0.5)dp.
* water column x in [0, 0.2], y in [0, 0.4], z in [0, 0.16]; cubic lattice
  with centres at (i+0.5)dp, dp = 0.005 -> 40 x 80 x 32 = 102 400 particles.
* rho0 = 1000, Tait EOS gamma = 7, c0 = 10 sqrt(2 g 0.4), Wendland C2 3-D
  kernel (PySPH ``WendlandQuintic``), h = 1.3 dp, artificial viscosity
  alpha = 0.1, delta-SPH density diffusion delta = 0.1, fixed dt = 0.25 h/c0.

PySPH's stock ``WCSPHScheme`` is used with its default integrator
(``PECIntegrator``: one right-hand-side evaluation per step). The script runs
``--warmup-steps`` steps, then ``--bench-steps`` timed steps with output
disabled, and prints one JSON line. Only the stepping is timed: particle
creation, the Cython code generation/compilation and the initial acceleration
evaluation are outside the timed window.

Run (OpenMP is enabled with compyle's ``--openmp`` flag)::

    OMP_NUM_THREADS=2 /usr/bin/python3 bench/pysph/dam_break_3d.py --openmp -q \
        --disable-output -d /tmp/pysph_db3d
"""

import json
import os
import sys
import time

import numpy as np

from pysph.base.kernels import WendlandQuintic
from pysph.base.utils import get_particle_array_wcsph
from pysph.solver.application import Application
from pysph.sph.integrator import EPECIntegrator, PECIntegrator
from pysph.sph.scheme import WCSPHScheme

DIM = 3
G = 9.80665
RHO0 = 1000.0
GAMMA = 7.0
HDX = 1.3
ALPHA = 0.1
BETA = 0.0
DELTA = 0.1
H_COLUMN = 0.4
C0 = 10.0 * np.sqrt(2.0 * G * H_COLUMN)

TANK = (1.0, 0.6, 0.16)      # Lx, Ly, Lz
COLUMN = (0.2, 0.4, 0.16)    # water column extents from the origin
N_WALL_LAYERS = 3

INTEGRATORS = {'pec': PECIntegrator, 'epec': EPECIntegrator}
# Number of compute_accelerations() calls in Integrator.one_timestep().
EVALS_PER_STEP = {'pec': 1, 'epec': 2}


def lattice(n, offset, dp):
    """Centres offset + (i + 0.5) dp for i in range(n)."""
    return offset + (np.arange(n) + 0.5) * dp


def make_geometry(dp):
    nfx, nfy, nfz = (int(round(c / dp)) for c in COLUMN)
    ntx, nty, ntz = (int(round(c / dp)) for c in TANK)
    nl = N_WALL_LAYERS

    xf, yf, zf = np.meshgrid(lattice(nfx, 0.0, dp), lattice(nfy, 0.0, dp),
                             lattice(nfz, 0.0, dp), indexing='ij')

    # Full lattice of the tank plus nl layers on every side, minus the
    # interior: a closed shell nl particles thick (faces, edges, corners).
    gx = lattice(ntx + 2 * nl, -nl * dp, dp)
    gy = lattice(nty + 2 * nl, -nl * dp, dp)
    gz = lattice(ntz + 2 * nl, -nl * dp, dp)
    xw, yw, zw = np.meshgrid(gx, gy, gz, indexing='ij')
    ix, iy, iz = np.meshgrid(np.arange(ntx + 2 * nl), np.arange(nty + 2 * nl),
                             np.arange(ntz + 2 * nl), indexing='ij')
    inside = ((ix >= nl) & (ix < ntx + nl) & (iy >= nl) & (iy < nty + nl) &
              (iz >= nl) & (iz < ntz + nl))
    wall = ~inside
    return ((xf.ravel(), yf.ravel(), zf.ravel()),
            (xw[wall], yw[wall], zw[wall]))


class DamBreak3DBench(Application):
    def initialize(self):
        self.step_times = []
        self.bench_result = None

    def add_user_options(self, group):
        group.add_argument('--dp', action='store', type=float, dest='dp',
                           default=0.005, help='Particle spacing (m).')
        group.add_argument('--bench-steps', action='store', type=int,
                           dest='bench_steps', default=200,
                           help='Number of timed steps.')
        group.add_argument('--warmup-steps', action='store', type=int,
                           dest='warmup_steps', default=5,
                           help='Untimed steps before the timed ones.')
        group.add_argument('--integrator', action='store', dest='integ',
                           choices=sorted(INTEGRATORS), default='pec',
                           help="'pec' = PECIntegrator (WCSPHScheme default, "
                           "1 RHS evaluation/step); 'epec' = EPECIntegrator "
                           "(2 RHS evaluations/step).")
        group.add_argument('--result-tag', action='store', dest='tag',
                           default='', help='Free text added to the JSON.')

    def consume_user_options(self):
        o = self.options
        self.dp = o.dp
        self.h0 = HDX * self.dp
        self.dt = 0.25 * self.h0 / C0
        self.nsteps = o.warmup_steps + o.bench_steps
        # The Application applies options.max_steps to the solver after
        # configure_scheme(), so the step count is fixed here.
        o.max_steps = self.nsteps

    def create_scheme(self):
        # h0 is reconfigured in configure_scheme() once --dp is known.  The
        # scheme's own --no-delta-sph/--alpha/... options can override these.
        return WCSPHScheme(
            ['fluid'], ['wall'], dim=DIM, rho0=RHO0, c0=C0, h0=HDX * 0.005,
            hdx=HDX, gamma=GAMMA, gx=0.0, gy=-G, gz=0.0, alpha=ALPHA,
            beta=BETA, delta=DELTA, nu=0.0, tensile_correction=False,
            hg_correction=False, update_h=False, delta_sph=True,
            summation_density=False,
        )

    def configure_scheme(self):
        o = self.options
        self.scheme.configure(h0=self.h0, hdx=HDX)
        self.scheme.configure_solver(
            kernel=WendlandQuintic(dim=DIM),
            integrator_cls=INTEGRATORS[o.integ],
            dt=self.dt, tf=(self.nsteps + 10) * self.dt,
            adaptive_timestep=False, n_damp=0, pfreq=10 ** 9,
        )

    def create_particles(self):
        (xf, yf, zf), (xw, yw, zw) = make_geometry(self.dp)
        m = RHO0 * self.dp ** 3
        fluid = get_particle_array_wcsph(
            name='fluid', x=xf, y=yf, z=zf, m=m, rho=RHO0, h=self.h0)
        wall = get_particle_array_wcsph(
            name='wall', x=xw, y=yw, z=zw, m=m, rho=RHO0, h=self.h0)
        self.scheme.setup_properties([fluid, wall])
        return [fluid, wall]

    def post_step(self, solver):
        self.step_times.append((time.perf_counter(), time.process_time()))

    def bench_json(self):
        from pysph.base.nnps import get_number_of_threads
        from compyle.config import get_config
        o = self.options
        w = o.warmup_steps
        times = self.step_times
        n_done = len(times) - w
        t0 = times[w - 1] if w > 0 else self._t_solve_start
        seconds = times[-1][0] - t0[0]
        # CPU time of this process (all threads) over the same window; on a
        # shared machine seconds*threads >> cpu_seconds signals contention.
        cpu_seconds = times[-1][1] - t0[1]
        pa = {p.name: p for p in self.particles}
        nf = pa['fluid'].get_number_of_particles()
        nw = pa['wall'].get_number_of_particles()
        use_omp = get_config().use_openmp
        return {
            'code': 'pysph',
            'threads': get_number_of_threads() if use_omp else 1,
            'fluid_particles': int(nf),
            'wall_particles': int(nw),
            'steps': int(n_done),
            'seconds': round(seconds, 4),
            'cpu_seconds': round(cpu_seconds, 4),
            'particle_steps_per_s': nf * n_done / seconds,
            'total_particle_steps_per_s': (nf + nw) * n_done / seconds,
            'warmup_steps': w,
            'dt': self.dt,
            'dp': self.dp,
            'openmp': bool(use_omp),
            'scheme': 'WCSPHScheme',
            'delta_sph': bool(self.scheme.delta_sph),
            'alpha': self.scheme.alpha,
            'delta': self.scheme.delta,
            'integrator': INTEGRATORS[o.integ].__name__,
            'rhs_evals_per_step': EVALS_PER_STEP[o.integ],
            'nnps': self.nnps.__class__.__name__,
            'pysph_version': __import__('pysph').__version__,
            'tag': o.tag,
        }


def main(argv=None):
    app = DamBreak3DBench()
    app.setup(argv)
    n_fluid = app.particles[0].get_number_of_particles()
    sys.stderr.write('setup done (incl. Cython build), %d fluid + %d wall '
                     'particles, dt = %.4g s, %d steps\n' %
                     (n_fluid, app.particles[1].get_number_of_particles(),
                      app.dt, app.nsteps))
    load_start = os.getloadavg()
    app._t_solve_start = (time.perf_counter(), time.process_time())
    app.solve()
    load_end = os.getloadavg()
    result = app.bench_json()
    result.update({
        'nproc': os.cpu_count(),
        'loadavg_start': [round(x, 2) for x in load_start],
        'loadavg_end': [round(x, 2) for x in load_end],
        'date': time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime()),
    })
    if result['steps'] != app.options.bench_steps:
        raise SystemExit('ran %d timed steps, expected %d'
                         % (result['steps'], app.options.bench_steps))
    fluid = app.particles[0]
    if not (np.all(np.isfinite(fluid.rho)) and np.all(np.isfinite(fluid.y))):
        raise SystemExit('non-finite fluid state after stepping')
    sys.stderr.write('fluid rho min/max %.2f/%.2f, y min %.5f\n' %
                     (fluid.rho.min(), fluid.rho.max(), fluid.y.min()))
    print(json.dumps(result), flush=True)


if __name__ == '__main__':
    main()
