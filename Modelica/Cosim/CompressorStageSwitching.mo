within Cosim;
model CompressorStageSwitching "CompressorStage with the switching check and relief valves (discrete states with hysteresis, FMI state events)"
  parameter Real d_piston(unit="m") = 0.06 "piston diameter (Table 5.1: 60 mm)";
  parameter Real d_rod(unit="m") = 0 "rod diameter (no rod)";
  parameter Real x_top(unit="m") = 0.218 "piston position at TDC in the mechanism frame (l1 + l2)";
  parameter Real V_dead(unit="m3") = 0.62e-3 "dead volume (Table 5.1: 0.62 L)";
  parameter Real Cv_suction(unit="1") = 22 "suction check valve maximum flow coefficient";
  parameter Real Cv_discharge(unit="1") = 20 "discharge check valve maximum flow coefficient";
  parameter Real p_crack_check(unit="Pa") = 0 "check valve cracking pressure";
  parameter Real p_max_check(unit="Pa") = 1e5 "check valve maximum opening pressure";
  parameter Real V_tank(unit="m3") = 1e-3 "tank volume (1 L)";
  parameter Real p_crack_relief(unit="Pa") = 8.7e5 "relief valve cracking pressure (gauge, tank to ambient)";
  parameter Real G_relief(unit="kg/(s.Pa)") = 1e-7 "relief valve mass flow gradient (10 g/s/bar)";
  parameter Real dp_hysteresis(unit="Pa") = 200 "hysteresis band of every valve's opening and closing pressure";
  parameter Real h_wall(unit="W/(m2.K)") = 0 "wall heat exchange coefficient of cylinder and tank";
  parameter Real A_wall(unit="m2") = 0.1 "wall heat exchange area of cylinder and tank";
  parameter Real p_amb(unit="Pa") = 101300 "ambient pressure (Table 5.1: 1.013 barA)";
  parameter Real T_amb(unit="K") = 293.15 "ambient temperature";
  parameter Real R(unit="J/(kg.K)") = 287 "specific gas constant";
  parameter Real gamma(unit="1") = 1.4 "ratio of specific heats at T_ref";
  parameter Real cp_a1(unit="J/(kg.K2)") = 0 "cp(T) = cp_ref + a1 dT + a2 dT^2 + a3 dT^3, dT = T - T_ref (0: constant cp)";
  parameter Real cp_a2(unit="J/(kg.K3)") = 0 "second-order coefficient of cp(T)";
  parameter Real cp_a3(unit="J/(kg.K4)") = 0 "third-order coefficient of cp(T)";
  parameter Real T_ref(unit="K") = 293.15 "reference temperature of cp(T); cp(T_ref) = gamma R / (gamma - 1)";
  input Real x(unit="m") "piston position (mechanism slider position)";
  input Real v(unit="m/s") "piston velocity";
  output Real p_cyl(unit="Pa") "cylinder pressure (absolute)";
  output Real p_tank(unit="Pa") "tank pressure (absolute)";
  output Real T_cyl(unit="K") "cylinder gas temperature";
  output Real T_tank(unit="K") "tank gas temperature";
  output Real V_cyl(unit="m3") "cylinder volume";
  output Real mdot_suction(unit="kg/s") "suction valve mass flow";
  output Real mdot_discharge(unit="kg/s") "discharge valve mass flow";
  output Real mdot_relief(unit="kg/s") "relief valve mass flow";
  output Real F_piston(unit="N") "gas force on the piston along the slider axis (Eq. 5.3)";
  Cosim.Ambient amb(p_amb=p_amb, T_amb=T_amb);
  Cosim.CheckValveSwitching suction(Cv=Cv_suction, p_crack=p_crack_check, p_max=p_max_check, R=R, gamma=gamma,
    dp_hysteresis=dp_hysteresis);
  Cosim.Chamber cyl(d_piston=d_piston, d_rod=d_rod, x_top=x_top, V_dead=V_dead, h_wall=h_wall,
    A_wall=A_wall, T_wall=T_amb, p_back=p_amb, R=R, gamma=gamma, cp_a1=cp_a1, cp_a2=cp_a2, cp_a3=cp_a3, T_ref=T_ref);
  Cosim.CheckValveSwitching discharge(Cv=Cv_discharge, p_crack=p_crack_check, p_max=p_max_check, R=R, gamma=gamma,
    dp_hysteresis=dp_hysteresis);
  Cosim.Tank tank(V=V_tank, h_wall=h_wall, A_wall=A_wall, T_wall=T_amb, R=R, gamma=gamma, cp_a1=cp_a1, cp_a2=cp_a2,
    cp_a3=cp_a3, T_ref=T_ref);
  Cosim.ReliefValveSwitching relief(p_crack=p_crack_relief, G=G_relief, dp_hysteresis=dp_hysteresis);
protected
  Real cp(unit="J/(kg.K)");
  Real h_amb(unit="J/kg") "specific enthalpy of the ambient air drawn in";
  Real dT_amb(unit="K");
equation
  cp = gamma*R/(gamma - 1);
  dT_amb = amb.T - T_ref;
  h_amb = cp*amb.T + cp_a1*dT_amb^2/2 + cp_a2*dT_amb^3/3 + cp_a3*dT_amb^4/4;
  suction.p_in = amb.p;
  suction.T_in = amb.T;
  suction.p_out = cyl.p;
  cyl.x = x;
  cyl.v = v;
  cyl.mdot_in = suction.mdot;
  cyl.H_in = suction.mdot*h_amb;
  cyl.mdot_out = discharge.mdot;
  discharge.p_in = cyl.p;
  discharge.T_in = cyl.T;
  discharge.p_out = tank.p;
  tank.mdot_in = discharge.mdot;
  tank.H_in = discharge.mdot*cyl.h;
  tank.mdot_out = relief.mdot;
  relief.p_in = tank.p;
  relief.p_out = amb.p;
  p_cyl = cyl.p;
  p_tank = tank.p;
  T_cyl = cyl.T;
  T_tank = tank.T;
  V_cyl = cyl.V;
  mdot_suction = suction.mdot;
  mdot_discharge = discharge.mdot;
  mdot_relief = relief.mdot;
  F_piston = cyl.F_piston;
  annotation(Documentation(info="<html><p>Ambient - suction check valve - cylinder chamber - discharge
check valve - tank - relief valve - ambient (Fig. 5.2). Inputs are the piston position and velocity
of the mechanism; the output F_piston is the gas force on the piston along the slider axis
(negative: towards the crank). Start states: ambient pressure and temperature in cylinder and
tank (the master sets them).</p></html>"), experiment(StopTime=3, Interval=5e-4, Tolerance=1e-6));
end CompressorStageSwitching;
