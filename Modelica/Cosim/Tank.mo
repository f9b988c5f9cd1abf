within Cosim;
model Tank "Fixed-volume pneumatic chamber with heat exchange (Table 5.1 component 14)"
  parameter Real V(unit="m3") = 1e-3 "volume";
  parameter Real h_wall(unit="W/(m2.K)") = 0 "wall heat exchange coefficient";
  parameter Real A_wall(unit="m2") = 0.1 "wall heat exchange area";
  parameter Real T_wall(unit="K") = 293.15 "wall temperature";
  parameter Real R(unit="J/(kg.K)") = 287 "specific gas constant";
  parameter Real gamma(unit="1") = 1.4 "ratio of specific heats at T_ref";
  parameter Real cp_a1(unit="J/(kg.K2)") = 0 "cp(T) = cp_ref + a1 dT + a2 dT^2 + a3 dT^3, dT = T - T_ref (0: constant cp)";
  parameter Real cp_a2(unit="J/(kg.K3)") = 0 "second-order coefficient of cp(T)";
  parameter Real cp_a3(unit="J/(kg.K4)") = 0 "third-order coefficient of cp(T)";
  parameter Real T_ref(unit="K") = 293.15 "reference temperature of cp(T); cp(T_ref) = gamma R / (gamma - 1)";
  input Real mdot_in(unit="kg/s") "mass flow in";
  input Real H_in(unit="W") "enthalpy flow in";
  input Real mdot_out(unit="kg/s") "mass flow out (at tank temperature)";
  output Real p(unit="Pa", start=101300) "pressure (absolute)";
  output Real T(unit="K", start=293.15) "temperature";
  output Real m(unit="kg") "gas mass";
  output Real h(unit="J/kg") "specific enthalpy of the gas";
protected
  Real cp(unit="J/(kg.K)") "cp at T_ref";
  Real cv(unit="J/(kg.K)");
  Real u(unit="J/kg");
  Real dT(unit="K");
  Real Q(unit="W");
equation
  cp = gamma*R/(gamma - 1);
  dT = T - T_ref;
  h = cp*T + cp_a1*dT^2/2 + cp_a2*dT^3/3 + cp_a3*dT^4/4;
  u = h - R*T;
  cv = cp + cp_a1*dT + cp_a2*dT^2 + cp_a3*dT^3 - R;
  Q = h_wall*A_wall*(T_wall - T);
  m = p*V/(R*T);
  der(T) = (H_in - mdot_out*h + Q - u*(mdot_in - mdot_out))/(m*cv);
  der(p) = p*((mdot_in - mdot_out)/m + der(T)/T);
  annotation(Documentation(info="<html><p>The chamber model with a constant volume (same cp(T)).</p></html>"));
end Tank;
