% Object-task (OT) affordances as CP-Logic (paper §3.1.3; SPEC §3).
%
%   P::task(X, Task, O)       :- robot(X), <O's class>.          one attended object
%   P::task(X, Task, O1, O2)  :- robot(X), <O1's class>, <O2's class>.   O1 then O2
%
% P is the class prior: how strongly most people link the class to the task. A user's
% learned habit for a group (O) or (O1, O2) replaces it (SPEC §5): the engine re-weights
% that group's ground choice node, and `intent export` writes the habit into the
% program. Write exactly one rule per (class, task) so that each derivable
% (objects, task) pair has one ground choice node; `intent lint` checks that.
% Sources: "paper" = Liu et al. 2025 §3.1.3; "ours" = our choice, reason given.

% --- one object -------------------------------------------------------------------
% paper: "0.9::task(X,use,O) :- robot(X), tool(O)".
0.9::task(X, use, O) :- robot(X), isa(O, tool).
% paper: "0.7::task(X,press,O) :- robot(X), controller(O)".
0.7::task(X, press, O) :- robot(X), isa(O, controller).
% ours: handing a carried object to the user is the most common request for it after
% its own function (ICF self-care: "handing over"); below use (0.9), above grasp.
0.6::task(X, pass, O) :- robot(X), isa(O, graspable).
% ours: grasping and holding is asked as often as putting down.
0.5::task(X, grasp, O) :- robot(X), isa(O, graspable).
% ours: putting a carried object down (on the robot's free place).
0.5::task(X, place, O) :- robot(X), isa(O, graspable).
% ours: furniture exists to have things placed on it; place is its main task.
0.8::task(X, place, O) :- robot(X), isa(O, furniture).
% ours: every object can be pushed, but it is rarely what the user wants.
0.3::task(X, push, O) :- robot(X), object(O).
% ours: pouring out is what a container is picked for, short of drinking (pass).
0.6::task(X, pourOut, O) :- robot(X), isa(O, container).
% ours: filling a refillable container alone (the robot pours into it) is less common.
0.5::task(X, pourIn, O) :- robot(X), isa(O, refillable).
% ours: putting something into it (a spoon into a cup) is the least common of the three.
0.3::task(X, insertIn, O) :- robot(X), isa(O, refillable).

% --- two objects, in attention order (O1 first) -------------------------------------
% ours: a tool is used on furniture (cutting on the table) less often than on its own.
0.6::task(X, use, O1, O2) :- robot(X), isa(O1, tool), isa(O2, furniture).
% ours: a tool used in a container (scooping from a bowl, stirring a cup).
0.5::task(X, use, O1, O2) :- robot(X), isa(O1, tool), isa(O2, container).
% ours: pointing at an object and then at furniture strongly suggests putting it there.
0.8::task(X, place, O1, O2) :- robot(X), isa(O1, graspable), isa(O2, furniture).
% paper: "0.93::task(X,pourOut,O1,O2) :- robot(X), canister(O1), openContainer(O2)";
% SPEC §3 widens the classes to (container, container); we keep the paper's 0.93.
0.93::task(X, pourOut, O1, O2) :- robot(X), isa(O1, container), isa(O2, container), O1 \= O2.
% ours: pouring from the second into the first is the reverse reading of the same
% gesture, less likely than pourOut (0.93) because attention usually starts at the source.
0.5::task(X, pourIn, O1, O2) :- robot(X), isa(O1, container), isa(O2, container), O1 \= O2.
% paper: "0.4::task(X,insertIn,O1,O2) :- robot(X), tool(O1), openContainer(O2)";
% SPEC §3 widens O1 to any graspable object; we keep the paper's 0.4.
0.4::task(X, insertIn, O1, O2) :- robot(X), isa(O1, graspable), isa(O2, openContainer), O1 \= O2.
