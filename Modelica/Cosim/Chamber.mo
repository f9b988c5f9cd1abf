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
  parameter Real gamma(unit="1") = 1.4 "ratio of specific heats";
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
protected
  Real A(unit="m2") "piston annulus area";
  Real dVdt(unit="m3/s");
  Real Q(unit="W") "wall heat flow into the gas";
  Real cp(unit="J/(kg.K)");
equation
  A = 3.141592653589793/4*(d_piston^2 - d_rod^2);
  V = V_dead + A*(x_top - x);
  dVdt = -A*v;
  m = p*V/(R*T);
  cp = gamma*R/(gamma - 1);
  Q = h_wall*A_wall*(T_wall - T);
  // internal energy U = p V/(gamma - 1): dU/dt = H_in - mdot_out cp T + Q - p dV/dt
  der(p) = ((gamma - 1)*(H_in - mdot_out*cp*T + Q) - gamma*p*dVdt)/V;
  der(T) = T*(der(p)/p + dVdt/V) - R*T*T/(p*V)*(mdot_in - mdot_out);
  F_piston = -(p - p_back)*A;
  annotation(Documentation(info="<html><p>States are pressure and temperature, so the start values
(ambient) are consistent for any piston position. Swept length s = x_top - x (Eq. 5.1 with the
mechanism's slider position), V = V_dead + s A (Eq. 5.2), force on the piston -(p - p_back) A
along the slider axis (Eq. 5.3, positive away from the crank). Closed and adiabatic it follows
p V^gamma = const exactly.</p></html>"));
end Chamber;
