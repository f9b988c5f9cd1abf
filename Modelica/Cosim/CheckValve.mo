within Cosim;
model CheckValve "Static check valve with linear saturated opening and a Cv compressible-flow law (Eqs. 5.4-5.5)"
  parameter Real Cv(unit="1") = 22 "maximum flow coefficient (US gpm/psi^0.5)";
  parameter Real p_crack(unit="Pa") = 0 "cracking pressure difference";
  parameter Real p_max(unit="Pa") = 1e5 "pressure difference of full opening (greater than p_crack)";
  parameter Real x_T(unit="1") = 0.7 "pressure differential ratio factor at choking (IEC 60534-2-1)";
  parameter Real R(unit="J/(kg.K)") = 287 "specific gas constant";
  parameter Real gamma(unit="1") = 1.4 "ratio of specific heats";
  input Real p_in(unit="Pa") "upstream (inlet) pressure";
  input Real T_in(unit="K") "upstream temperature";
  input Real p_out(unit="Pa") "downstream (outlet) pressure";
  output Real opening(unit="1") "static fractional opening o_v (Eq. 5.5)";
  output Real mdot(unit="kg/s") "mass flow from inlet to outlet (>= 0)";
  output Real x_ratio(unit="1") "pressure drop ratio used by the flow law, limited at choking";
protected
  Real dp(unit="Pa") "net opening pressure (Eq. 5.4)";
  Real x_choke(unit="1");
equation
  dp = p_in - p_out - p_crack;
  opening = min(max(dp/(p_max - p_crack), 0), 1);
  x_choke = gamma/1.4*x_T;
  x_ratio = min(max((p_in - p_out)/p_in, 0), x_choke);
  // IEC 60534-2-1 gas flow: W = N6 Cv Y sqrt(x p1 rho1), N6 = 27.3 kg/h for p in bar; Y = 1 - x/(3 x_choke)
  mdot = opening*27.3/3600*Cv*(1 - x_ratio/(3*x_choke))*sqrt(x_ratio*p_in/1e5*p_in/(R*T_in));
  annotation(Documentation(info="<html><p>Normally closed; opens linearly between the cracking
pressure and the maximum opening pressure and saturates fully open beyond (static behaviour, no
valve dynamics). The flow through the open area follows the IEC 60534-2-1 compressible-flow
equation in terms of the flow coefficient Cv; above the choking pressure ratio the flow is
choked (x = gamma/1.4 x_T, Y = 2/3). Reverse flow is blocked.</p></html>"));
end CheckValve;
