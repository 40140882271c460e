~Version information
 VERS.                 2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0
 WRAP.                  NO : ONE LINE PER TIME STEP
~Well information
#MNEM.UNIT        DATA               DESCRIPTION
 STRT.S           0.0              : START TIME
 STOP.S           5.5              : STOP TIME
 STEP.S           0.5              : STEP
 NULL.            -999.25          : NULL VALUE
 COMP.            STICKSLIP TEST   : COMPANY
 WELL.            HAND-WRITTEN 1   : WELL
 DATE.            2024-03-01       : LOG DATE
~Curve information
#MNEM.UNIT        API CODE           CURVE DESCRIPTION
 ETIM.S                            : ELAPSED TIME
 RPMA.RPM                          : SURFACE ROTARY SPEED
 TQA .KN.M                         : SURFACE TORQUE
 HKLA.KLBF                         : HOOK LOAD
 DBTM.F                            : BIT DEPTH
 BPOS.M                            : BLOCK POSITION
~Parameter information
 BS  .IN          8.5              : BIT SIZE
~Other
 A start-up after a connection, written by hand after the LAS 2.0 specification
 (CWLS 1992, updated 2017) for the tests of stickslip-case; torque NULL at 3.5 s.
~A  ETIM    RPMA     TQA    HKLA    DBTM   BPOS
   0.0     0.0    1.00   250.0  8202.0   20.0
   0.5     0.0    2.50   250.1  8202.0   20.0
   1.0    15.0    4.00   250.2  8202.0   20.0
   1.5    30.0    5.50   250.3  8202.0   20.0
   2.0    45.0    7.00   250.4  8202.0   20.0
   2.5    60.0    8.50   250.5  8202.0   20.0
   3.0    60.0   10.00   250.6  8202.0   20.0
   3.5    60.0 -999.25   250.7  8202.0   20.0
   4.0    60.0   13.00   250.8  8202.0   20.0
   4.5    60.0   14.50   250.9  8202.0   20.0
   5.0    60.0   16.00   251.0  8202.0   20.0
   5.5    60.0   17.50   251.1  8202.0   20.0
