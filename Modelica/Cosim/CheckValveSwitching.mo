within Cosim;
model CheckValveSwitching "Check valve of CheckValve in a switching form: a discrete open/closed state with hysteresis (FMI state events)"
  parameter Real Cv(unit="1") = 22 "maximum flow coefficient (US gpm/psi^0.5)";
  parameter Real p_crack(unit="Pa") = 0 "cracking pressure difference";
  parameter Real p_max(unit="Pa") = 1e5 "pressure difference of full opening (greater than p_crack)";
  parameter Real x_T(unit="1") = 0.7 "pressure differential ratio factor at choking (IEC 60534-2-1)";
  parameter Real R(unit="J/(kg.K)") = 287 "specific gas constant";
  parameter Real gamma(unit="1") = 1.4 "ratio of specific heats";
  parameter Real dp_hysteresis(unit="Pa") = 200 "hysteresis band: opens above p_crack + band/2, closes below p_crack - band/2";
  input Real p_in(unit="Pa") "upstream (inlet) pressure";
  input Real T_in(unit="K") "upstream temperature";
  input Real p_out(unit="Pa") "downstream (outlet) pressure";
  output Real opening(unit="1") "fractional opening: the static o_v of Eq. 5.5 while open, 0 while closed";
  output Real mdot(unit="kg/s") "mass flow from inlet to outlet (>= 0)";
  output Real x_ratio(unit="1") "pressure drop ratio used by the flow law, limited at choking";
  Real open(unit="1", start=0, fixed=true) "1 open, 0 closed; changes only at events";
protected
  Real dp(unit="Pa") "net opening pressure (Eq. 5.4)";
  Real x_choke(unit="1");
equation
  der(open) = 0;
  dp = p_in - p_out - p_crack;
  opening = open*min(max(dp/(p_max - p_crack), 0), 1);
  x_choke = gamma/1.4*x_T;
  x_ratio = min(max((p_in - p_out)/p_in, 0), x_choke);
  mdot = opening*27.3/3600*Cv*(1 - x_ratio/(3*x_choke))*sqrt(x_ratio*p_in/1e5*p_in/(R*T_in));
  when dp > dp_hysteresis/2 then
    reinit(open, 1);
  elsewhen dp < -dp_hysteresis/2 then
    reinit(open, 0);
  end when;
  annotation(Documentation(info="<html><p>The static check valve of CheckValve (Eqs. 5.4-5.5, the same
flow law) with a discrete state: it opens when the net pressure difference rises above half the
hysteresis band and closes when it falls below minus half of it, each at an FMI state event; while
open the opening follows the static characteristic, while closed there is no flow. With a narrow band
it is the smooth valve with its switching made explicit (the flow it misses or adds inside the band
is below dp_hysteresis / (p_max - p_crack) of full flow).</p></html>"));
end CheckValveSwitching;
