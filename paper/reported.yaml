# The paper's numbers, transcribed once from /work/shared/paper/es-sac-arm-swing.md (§4–§5).
# The report (armswing report --reported paper/reported.yaml) puts ours beside these.
# Metric keys match results/metrics/gait_metrics.parquet columns (analysis/schema.py).
# Units: V_y, abs_V_x m/s; dz, abs_X m; abs_P W; abs_P_per_V_y J/m; abs_tau N*m; abs_tau_per_V_y N*m*s/m.

source: "Human-like arm swing strategies in ES-SAC humanoid gait: Stability and performance on flat vs rough terrain"

table1:
  table: "Table 1 — value ranges of the reward terms before multiplication by their weights (min–max across seeds after convergence)"
  rows:
    reward_duration:      {row: "Duration reward r_d",            low: 0.025, high: 0.025}
    reward_forward:       {row: "Forward velocity reward r_f (m/s)", low: -0.5, high: 2.5}
    reward_lateral:       {row: "Lateral penalty r_l (m²)",        low: 0, high: 0.025}
    reward_vertical:      {row: "Vertical penalty r_v (m²/s²)",    low: 0, high: 0.05}
    reward_power:         {row: "Power penalty r_p (W)",           low: -1000, high: 4000}
    reward_arm_antiphase: {row: "Arm–leg antiphase r_a1 (rad²)",   low: -0.5, high: 1.5}
    reward_arm_symmetry:  {row: "Arm swing symmetry r_a2 (rad²)",  low: 0, high: 0.8}

table6:
  table: "Table 6 — average reward and Q0, median [IQR], n = 5 (training, flat)"
  rows:
    normal:      {row: "Normal",      average_reward: {median: 8760, q1: 8049, q3: 8960}, q0: {median: 92.3, q1: 82.5, q3: 100}}
    anti_normal: {row: "Anti-normal", average_reward: {median: 8020, q1: 7207, q3: 8220}, q0: {median: 82.5, q1: 78.4, q3: 86.3}}
    fixed:       {row: "Fixed arms",  average_reward: {median: 1540, q1: 1400, q3: 1680}, q0: {median: 54.4, q1: 51.6, q3: 61.0}}
  tests:   # §4 text on Figure 3(b)-(c): KW normal vs anti-normal
    average_reward: {row: "Figure 3(b) text", p: 0.0096, eta2_H: 0.637}
    q0:             {row: "Figure 3(c) text", p: 0.013, eta2_H: 0.592}

table7:
  table: "Table 7 — gait metrics in the steady-state window (flat terrain), group mean"
  rows:
    normal:      {row: "Normal",      V_y: 1.5423, abs_V_x: 0.1678, dz: -0.0545, abs_X: 0.2242, abs_P: 841.93, abs_P_per_V_y: 545.91, abs_tau: 324.11, abs_tau_per_V_y: 210.15}
    anti_normal: {row: "Anti-normal", V_y: 1.6189, abs_V_x: 0.1747, dz: -0.0599, abs_X: 0.2280, abs_P: 901.97, abs_P_per_V_y: 557.14, abs_tau: 306.97, abs_tau_per_V_y: 189.61}
    fixed:       {row: "Fixed arms",  V_y: 1.0094, abs_V_x: 0.1410, dz: -0.0586, abs_X: 0.1810, abs_P: 539.07, abs_P_per_V_y: 534.03, abs_tau: 197.76, abs_tau_per_V_y: 195.91}

table8:
  table: "Table 8 — gait metrics in the steady-state window (uneven terrain), median [IQR] across 5 terrain seeds"
  rows:
    normal:
      row: "Normal"
      V_y: {median: 1.5929, iqr: 0.68}
      abs_V_x: {median: 0.1662, iqr: 0.03}
      dz: {median: 0.0089, iqr: 0.01}
      abs_X: {median: 0.4517, iqr: 0.36}
      abs_P: {median: 768.33, iqr: 187}
      abs_P_per_V_y: {median: 482.35, iqr: 185}
      abs_tau: {median: 324.28, iqr: 13}
      abs_tau_per_V_y: {median: 203.58, iqr: 82}
    anti_normal:
      row: "Anti-normal"
      V_y: {median: 1.662, iqr: 0.6}
      abs_V_x: {median: 0.1615, iqr: 0.01}
      dz: {median: 0.0002, iqr: 0.02}
      abs_X: {median: 0.2843, iqr: 0.17}
      abs_P: {median: 920.95, iqr: 442}
      abs_P_per_V_y: {median: 554.13, iqr: 164}
      abs_tau: {median: 314.39, iqr: 28}
      abs_tau_per_V_y: {median: 189.17, iqr: 61}
    fixed:
      row: "Fixed arms"
      V_y: {median: 1.0644, iqr: 0.23}
      abs_V_x: {median: 0.1165, iqr: 0.03}
      dz: {median: -0.0477, iqr: 0.02}
      abs_X: {median: 0.3294, iqr: 0.06}
      abs_P: {median: 522.48, iqr: 50}
      abs_P_per_V_y: {median: 490.88, iqr: 146}
      abs_tau: {median: 198.88, iqr: 15}
      abs_tau_per_V_y: {median: 186.85, iqr: 79}

figure3_energy:
  table: "§4 text on Figure 3(j)-(l): seed medians (flat)"
  rows:
    normal:      {row: "Normal",      W_step: 1830, W_dist: 540, CoT: 1.1}
    anti_normal: {row: "Anti-normal", W_step: 2120, W_dist: 586, CoT: 1.2}
    fixed:       {row: "Fixed arms",  W_step: 656,  W_dist: 515, CoT: 1.1}

collins_2009:
  table: "Collins, Adamczyk & Kuo 2009, Proc R Soc B 276:3679 (cited in §4-§5; /work/shared/REFERENCES.md)"
  rows:
    held_arms_metabolic:   {row: "held (fixed) arms vs normal, net metabolic cost", pct: 12}
    anti_normal_metabolic: {row: "anti-normal vs normal, net metabolic cost", pct: 26}
    no_swing_free_moment:  {row: "no arm swing vs normal, vertical free moment", pct: 63}
  caveat: >-
    The paper's energy is mechanical (sum of absolute joint power |tau*omega|), not metabolic; the
    simulator models no basal metabolism nor actuator losses, so absolute percentages are not
    interchangeable, only indicative of trends (§5).
