// Dimensionless Hill-muscle curves and first-order activation dynamics after Thelen 2003 (J Biomech Eng
// 125:70-77). Lengths are normalised by the optimal fibre length, velocities by the maximum contraction
// velocity, forces by the maximum isometric force; time constants in s.
#pragma once

namespace trochlea {

// Shape constants of Thelen's curves. Defaults: those of OpenSim's Thelen2003Muscle (opensim-core
// Thelen2003Muscle.cpp): gamma 0.45, k_PE 5, eps0 0.6 (passive fibre strain at F_max), A_f 0.25, f_len 1.8.
struct ThelenCurveParams {
    double active_shape = 0.45;            // gamma: width of the Gaussian active force-length curve
    double passive_shape = 5.0;            // k_PE: exponential shape factor of the passive curve
    double passive_strain_at_one = 0.6;    // eps0: fibre strain l~ - 1 at which the passive force is F_max
    double fv_shape = 0.25;                // A_f: curvature of the Hill hyperbola (shortening)
    double fv_max_lengthening = 1.8;       // f_len: asymptotic force ratio when lengthening fast
};

// Active force-length (Thelen 2003): f_L = exp(-(l~ - 1)^2 / gamma); f_L(1) = 1.
double activeForceLength(const ThelenCurveParams& c, double normalized_fibre_length);

// Passive force-length (Thelen 2003), zero at and below the optimal length (as in OpenSim):
// f_PE = (exp(k_PE (l~ - 1) / eps0) - 1) / (exp(k_PE) - 1) for l~ > 1; f_PE(1 + eps0) = 1.
double passiveForceLength(const ThelenCurveParams& c, double normalized_fibre_length);
// Integral of f_PE from 1 to l~ (dimensionless; times F_max l_opt it is the passive fibre energy in J).
double passiveForceLengthIntegral(const ThelenCurveParams& c, double normalized_fibre_length);

// Force-velocity multiplier: Thelen's eqs. 6-7 solved for the force at a given velocity. v~ = v_fibre /
// (V_max(a) l_opt), negative shortening; with x = f_V:
//   shortening, -1 <= v~ <= 0:  x = (1 + v~) / (1 - v~ / A_f)         (f_V(0) = 1, f_V(-1) = 0; 0 below -1)
//   lengthening, v~ > 0:        x = (1 + c f_len v~) / (1 + c v~),  c = (2 + 2/A_f) / (f_len - 1)
// (slope 1 + 1/A_f at v~ = 0- and twice that at 0+, as in Thelen; x -> f_len as v~ -> infinity).
double forceVelocity(const ThelenCurveParams& c, double normalized_fibre_velocity);

// Thelen's activation scaling of the maximum contraction velocity: V_max(a) = (0.25 + 0.75 a) V_max.
double maxVelocityScale(double activation);

// First-order activation dynamics da/dt = (u - a) / tau (1/s), u the excitation in [0, 1]:
// - Thelen2003 (Thelen 2003, after Winters 1995): tau = tau_act (0.5 + 1.5 a) while u > a, else
//   tau_deact / (0.5 + 1.5 a); a step response solves t(a) in closed form (see the tests).
// - Linear: tau = tau_act while u > a, else tau_deact; a step response is exactly exponential.
enum class ActivationForm { Thelen2003, Linear };
double activationRate(ActivationForm form, double excitation, double activation, double tau_activation_s,
                      double tau_deactivation_s);

}  // namespace trochlea
