% Object ontology (paper §3.1.2, Fig. 2a; SPEC §2).
%
% The robot, the classes, the objects and which class each object belongs to.
% A scene adds `object(Name).` for every attended object and `has_part(Name, Part).`
% for every detected functional part (see intent/engine.py); nothing here is
% probabilistic: class membership is deterministic knowledge (paper: "furniture(O) <-
% chair(O)" is a deterministic rule).

% The actor X of every task and action rule: the wheelchair-mounted Kinova Jaco.
robot(jaco).

% --- classes ---------------------------------------------------------------------
% class(C): a class name the affordance rules may use in isa(O, C).
class(furniture).
class(controller).
class(container).
class(openContainer).
class(canister).
class(tool).
% Two classes of ours that Fig. 2a does not draw but the SPEC §3 table needs:
%  graspable  - objects the arm can pick up and carry (every object except the
%               furniture and the wall switch: the rows with pass/grasp/place);
%  refillable - containers with a mouth something can be poured or put into
%               (cup, bowl, mug, bottle; not a can, which the table gives no
%               pourIn/insertIn).
class(graspable).
class(refillable).

% subclass_of(Sub, Super): the class tree.
subclass_of(openContainer, container).
subclass_of(canister, container).

% --- objects ---------------------------------------------------------------------
% object_class(Object, Class): one fact per (object, class); an object may belong to
% several classes. The order of first mention is the rule base's object order.
object_class(chair, furniture).
object_class(table, furniture).
object_class(remote, controller).
object_class(remote, graspable).
object_class(switch, controller).
object_class(cup, openContainer).
object_class(cup, graspable).
object_class(cup, refillable).
object_class(bowl, openContainer).
object_class(bowl, graspable).
object_class(bowl, refillable).
object_class(mug, openContainer).
object_class(mug, graspable).
object_class(mug, refillable).
object_class(bottle, canister).
object_class(bottle, graspable).
object_class(bottle, refillable).
object_class(can, canister).
object_class(can, graspable).
object_class(knife, tool).
object_class(knife, graspable).
object_class(scoop, tool).
object_class(scoop, graspable).
object_class(toothbrush, tool).
object_class(toothbrush, graspable).
object_class(hammer, tool).
object_class(hammer, graspable).

% --- class membership of the scene's objects ---------------------------------------
% isa(O, C): attended object O belongs to class C, directly or through the class tree.
% This is the paper's tool(O), furniture(O), ... written once for every class.
isa(O, C) :- object(O), object_class(O, K), class_at_or_above(K, C).

class_at_or_above(C, C).
class_at_or_above(K, C) :- subclass_of(K, S), class_at_or_above(S, C).
