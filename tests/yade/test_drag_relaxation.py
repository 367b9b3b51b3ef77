# yade -n -x: a lone sphere with the densus drag engine (YADE's NewtonIntegrator moving it)
# relaxes to the streaming flow at the Stokes time constant: v_x(t) = U (1 - exp(-t/tau)),
# tau = m / (6 pi eta a); its spin to Omega_z = -(1/2) dU_x/dy with tau_r = I / (8 pi eta a^3).
# Simple shear from O.cell.velGrad in a periodic cell, and the sinusoidal flow in a fixed cell.
import math
import os
import sys

# yade runs the script through execfile: __file__ is yade's own, sys.argv[0] the script.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402


def main():
    from yade import utils
    from yade.minieigenHP import Matrix3, Vector3
    from yade.wrapper import ForceResetter, NewtonIntegrator, Omega

    import densus_yade as dy

    O = Omega()
    a, rho, eta = 1.4, 1.0, 0.7
    m = rho * 4 / 3 * math.pi * a ** 3
    tau, tau_r = m / (6 * math.pi * eta * a), 0.4 * m * a * a / (8 * math.pi * eta * a ** 3)
    for flow in ("shear", "sinusoidal"):
        O.reset()
        O.periodic = True
        O.cell.setBox(10, 16, 10)
        y = 3.0
        b = utils.sphere([4.0, y, 5.0], a)
        b.material.density = rho
        b.state.mass, b.state.inertia = m, Vector3(1, 1, 1) * 0.4 * m * a * a
        i = O.bodies.append(b)
        if flow == "shear":
            g = 0.05
            O.cell.velGrad = Matrix3(0, g, 0, 0, 0, 0, 0, 0, 0)
            drag = dy.StokesDrag("shear", eta=eta)
            U, dU = g * y, g  # YADE's field velGrad . r
        else:
            kappa = 0.2
            drag = dy.StokesDrag("sinusoidal", kappa=kappa, eta=eta)
            U = kappa * math.sin(2 * math.pi * y / 16)
            dU = kappa * 2 * math.pi / 16 * math.cos(2 * math.pi * y / 16)
        O.engines = [ForceResetter(), dy.engine(drag), NewtonIntegrator(damping=0)]
        O.dt = tau / 4000
        O.step()  # NewtonIntegrator gives the sphere the affine velocity once: undo it
        st = O.bodies[i].state
        st.vel, st.angVel = Vector3(0, 0, 0), Vector3(0, 0, 0)
        t0 = O.time
        for target in (tau, 3 * tau):
            O.run(int(round((t0 + target - O.time) / O.dt)), True)
            t = O.time - t0
            # Leapfrog: the velocity is a half step behind the position.
            y_now = st.pos[1]
            if flow == "sinusoidal":
                U = kappa * math.sin(2 * math.pi * y_now / 16)
            else:
                U = g * y_now
            ref.close(f"{flow}: v_x at t = {t / tau:.2f} tau", st.vel[0],
                      U * (1 - math.exp(-(t - 0.5 * O.dt) / tau)), 2e-3)
            ref.close(f"{flow}: v_y, v_z", [st.vel[1], st.vel[2]], [0, 0], 0, 1e-12)
            ref.close(f"{flow}: w_z at t = {t / tau:.2f} tau", st.angVel[2],
                      -0.5 * dU * (1 - math.exp(-(t - 0.5 * O.dt) / tau_r)), 3e-3)
    # A wrong time constant is visible: exp(-1) vs exp(-1.1) differ by 6 %, far above 2e-3.


ref.run(main)
