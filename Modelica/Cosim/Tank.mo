within Cosim;
model Tank "Fixed-volume pneumatic chamber with heat exchange (Table 5.1 component 14)"
  parameter Real V(unit="m3") = 1e-3 "volume";
  parameter Real h_wall(unit="W/(m2.K)") = 0 "wall heat exchange coefficient";
  parameter Real A_wall(unit="m2") = 0.1 "wall heat exchange area";
  parameter Real T_wall(unit="K") = 293.15 "wall temperature";
  parameter Real R(unit="J/(kg.K)") = 287 "specific gas constant";
  parameter Real gamma(unit="1") = 1.4 "ratio of specific heats";
  input Real mdot_in(unit="kg/s") "mass flow in";
  input Real H_in(unit="W") "enthalpy flow in";
  input Real mdot_out(unit="kg/s") "mass flow out (at tank temperature)";
  output Real p(unit="Pa", start=101300) "pressure (absolute)";
  output Real T(unit="K", start=293.15) "temperature";
  output Real m(unit="kg") "gas mass";
protected
  Real cp(unit="J/(kg.K)");
  Real Q(unit="W");
equation
  cp = gamma*R/(gamma - 1);
  Q = h_wall*A_wall*(T_wall - T);
  m = p*V/(R*T);
  der(p) = (gamma - 1)*(H_in - mdot_out*cp*T + Q)/V;
  der(T) = T*der(p)/p - R*T*T/(p*V)*(mdot_in - mdot_out);
  annotation(Documentation(info="<html><p>The chamber model with a constant volume.</p></html>"));
end Tank;
