# Table 4.3: the relatively complex hop profile of Sec. 4.4 (Fig. 4.9).
segments:
  - {hops: 5, height_m: 0.58, velocity_m_s: 0.0}
  - {hops: 5, height_m: 0.60, velocity_m_s: 0.0}
  - {hops: 5, height_m: 0.58, velocity_m_s: 0.0}
  - {hops: 7, height_m: 0.58, velocity_m_s: -0.40}
  - {hops: 8, height_m: 0.58, velocity_m_s: 0.0}
  - {hops: 7, height_m: 0.58, velocity_m_s: 0.40}
  - {hops: 8, height_m: 0.58, velocity_m_s: 0.0}
  - {hops: 5, height_m: 0.60, velocity_m_s: -0.20}
  - {hops: 5, height_m: 0.58, velocity_m_s: 0.0}
