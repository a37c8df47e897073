# Table 4.1: the simple profile the thesis used to compare hopping before and after on-line
# adaptation (Sec. 4.3).
segments:
  - {hops: 15, height_m: 0.58, velocity_m_s: 0.0}
  - {hops: 15, height_m: 0.58, velocity_m_s: -0.20}
