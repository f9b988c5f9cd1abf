within Cosim;
model Chamber "Variable-volume pneumatic chamber of a piston: ideal-gas mass and energy balance (Eqs. 5.1-5.3)"
  parameter Real d_piston(unit="m") = 0.06 "piston diameter d_p";
  parameter Real d_rod(unit="m") = 0 "rod diameter d_r";
  parameter Real x_top(unit="m") = 0.218 "piston position (mechanism frame) where the swept length is zero";
  parameter Real V_dead(unit="m3") = 0.62e-3 "dead volume";
  parameter Real h_wall(unit="W/(m2.K)") = 0 "wall heat exchange coefficient";
  parameter Real A_wall(unit="m2") = 0.1 "wall heat exchange area";
  parameter Real T_wall(unit="K") = 293.15 "wall temperature";
  parameter Real p_back(unit="Pa") = 101300 "pressure on the back of the piston";
  parameter Real R(unit="J/(kg.K)") = 287 "specific gas constant";
  parameter Real gamma(unit="1") = 1.4 "ratio of specific heats at T_ref";
  parameter Real cp_a1(unit="J/(kg.K2)") = 0 "cp(T) = cp_ref + a1 dT + a2 dT^2 + a3 dT^3, dT = T - T_ref (0: constant cp)";
  parameter Real cp_a2(unit="J/(kg.K3)") = 0 "second-order coefficient of cp(T)";
  parameter Real cp_a3(unit="J/(kg.K4)") = 0 "third-order coefficient of cp(T)";
  parameter Real T_ref(unit="K") = 293.15 "reference temperature of cp(T); cp(T_ref) = gamma R / (gamma - 1)";
  input Real x(unit="m") "piston position along the mechanism's slider axis";
  input Real v(unit="m/s") "piston velocity";
  input Real mdot_in(unit="kg/s") "mass flow into the chamber";
  input Real H_in(unit="W") "enthalpy flow into the chamber";
  input Real mdot_out(unit="kg/s") "mass flow out of the chamber (leaves at chamber temperature)";
  output Real p(unit="Pa", start=101300) "chamber pressure (absolute)";
  output Real T(unit="K", start=293.15) "gas temperature";
  output Real V(unit="m3") "chamber volume (Eq. 5.2)";
  output Real m(unit="kg") "gas mass";
  output Real F_piston(unit="N") "gas force on the piston along +x (Eq. 5.3, net of the back pressure)";
  output Real h(unit="J/kg") "specific enthalpy of the gas, integral of cp(T) dT from 0 K";
protected
  Real A(unit="m2") "piston annulus area";
  Real dVdt(unit="m3/s");
  Real Q(unit="W") "wall heat flow into the gas";
  Real cp(unit="J/(kg.K)") "cp at T_ref";
  Real cv(unit="J/(kg.K)") "cv(T) = cp(T) - R";
  Real u(unit="J/kg") "specific internal energy h - R T";
  Real dT(unit="K");
equation
  A = 3.141592653589793/4*(d_piston^2 - d_rod^2);
  V = V_dead + A*(x_top - x);
  dVdt = -A*v;
  m = p*V/(R*T);
  cp = gamma*R/(gamma - 1);
  dT = T - T_ref;
  h = cp*T + cp_a1*dT^2/2 + cp_a2*dT^3/3 + cp_a3*dT^4/4;
  u = h - R*T;
  cv = cp + cp_a1*dT + cp_a2*dT^2 + cp_a3*dT^3 - R;
  Q = h_wall*A_wall*(T_wall - T);
  // energy balance d(m u)/dt = H_in - mdot_out h + Q - p dV/dt with m = p V / (R T) (Eq. 5.1 with cp(T));
  // with constant cp (cp_a1 = cp_a2 = cp_a3 = 0) u = cv T and it is the constant-property model
  der(T) = (H_in - mdot_out*h + Q - p*dVdt - u*(mdot_in - mdot_out))/(m*cv);
  der(p) = p*((mdot_in - mdot_out)/m + der(T)/T - dVdt/V);
  F_piston = -(p - p_back)*A;
  annotation(Documentation(info="<html><p>States are pressure and temperature, so the start values
(ambient) are consistent for any piston position. Swept length s = x_top - x (Eq. 5.1 with the
mechanism's slider position), V = V_dead + s A (Eq. 5.2), force on the piston -(p - p_back) A
along the slider axis (Eq. 5.3, positive away from the crank). Ideal gas with a temperature-dependent
cp(T) (a cubic about T_ref; with cp_a1 = cp_a2 = cp_a3 = 0 the constant-property model, which closed
and adiabatic follows p V^gamma = const exactly).</p></html>"));
end Chamber;
