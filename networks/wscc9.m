function mpc = wscc9
%WSCC9  The WSCC 3-machine, 9-bus system in MATPOWER case format (version 2).
%   Written for lyapkit from the published data of P. M. Anderson and A. A. Fouad, "Power
%   System Control and Stability", 2nd ed., Example 2.6 / Fig. 2.18, with their numbering:
%   generators at buses 1-3, step-up transformers 1-4, 2-7 and 3-9, loads at 5, 6 and 8.
%   All impedances in p.u. on 100 MVA; BR_B is the total line charging (2 x B/2).
%   The published load flow: |V| = 1.040, 1.025, 1.025, 1.026, 0.996, 1.013, 1.026, 1.016,
%   1.032 p.u. at buses 1..9; G1 = 71.6 MW + j27.0 Mvar.

mpc.version = '2';

%% system MVA base
mpc.baseMVA = 100;

%% bus data
%	bus_i	type	Pd	Qd	Gs	Bs	area	Vm	Va	baseKV	zone	Vmax	Vmin
mpc.bus = [
	1	3	0	0	0	0	1	1.040	0	16.5	1	1.1	0.9;
	2	2	0	0	0	0	1	1.025	0	18.0	1	1.1	0.9;
	3	2	0	0	0	0	1	1.025	0	13.8	1	1.1	0.9;
	4	1	0	0	0	0	1	1	0	230	1	1.1	0.9;
	5	1	125	50	0	0	1	1	0	230	1	1.1	0.9;
	6	1	90	30	0	0	1	1	0	230	1	1.1	0.9;
	7	1	0	0	0	0	1	1	0	230	1	1.1	0.9;
	8	1	100	35	0	0	1	1	0	230	1	1.1	0.9;
	9	1	0	0	0	0	1	1	0	230	1	1.1	0.9;
];

%% generator data
%	bus	Pg	Qg	Qmax	Qmin	Vg	mBase	status	Pmax	Pmin
mpc.gen = [
	1	0	0	300	-300	1.040	247.5	1	250	10;
	2	163	0	300	-300	1.025	192.0	1	300	10;
	3	85	0	300	-300	1.025	128.0	1	270	10;
];

%% branch data
%	fbus	tbus	r	x	b	rateA	rateB	rateC	ratio	angle	status	angmin	angmax
mpc.branch = [
	1	4	0	0.0576	0	250	250	250	0	0	1	-360	360;
	4	5	0.010	0.085	0.176	250	250	250	0	0	1	-360	360;
	4	6	0.017	0.092	0.158	250	250	250	0	0	1	-360	360;
	5	7	0.032	0.161	0.306	250	250	250	0	0	1	-360	360;
	6	9	0.039	0.170	0.358	150	150	150	0	0	1	-360	360;
	7	8	0.0085	0.072	0.149	250	250	250	0	0	1	-360	360;
	8	9	0.0119	0.1008	0.209	250	250	250	0	0	1	-360	360;
	2	7	0	0.0625	0	250	250	250	0	0	1	-360	360;
	3	9	0	0.0586	0	300	300	300	0	0	1	-360	360;
];
