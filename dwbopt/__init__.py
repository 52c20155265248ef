"""dwbopt: double-wishbone suspension kinematics and hardpoint design with CasADi and IPOPT.

The method is that of Mori, "Consideration on Geometry Calculation Method of Automotive
Suspension and Steering Systems" (method B: closed-form mechanism kinematics), turned into
one symbolic CasADi model that serves both analysis and optimisation.
"""

__version__ = "0.1.0"
