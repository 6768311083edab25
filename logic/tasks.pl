% Tasks and the task ontology (paper §3.1.2, Fig. 2b; SPEC §2).
%
% task_name(T): the nine tasks a user may intend.
task_name(pass).
task_name(use).
task_name(pourIn).
task_name(pourOut).
task_name(grasp).
task_name(place).
task_name(push).
task_name(press).
task_name(insertIn).

% The task ontology groups the tasks: task_kind(Task, Kind). The paper's own example is
% pour(T) :- pourOut(T), pour(T) :- pourIn(T); the other groups are ours (Fig. 2b is
% not legible in the text):
%  pour       - liquid leaves one container for another;
%  transfer   - the object changes place (handed over, put down, put in);
%  manipulate - the object is acted on where it is;
%  toolUse    - the object acts on something else.
task_kind(pourOut, pour).
task_kind(pourIn, pour).
task_kind(pass, transfer).
task_kind(place, transfer).
task_kind(insertIn, transfer).
task_kind(grasp, manipulate).
task_kind(push, manipulate).
task_kind(press, manipulate).
task_kind(use, toolUse).

% The paper's pour(T), and the same for every kind.
pour(T) :- task_kind(T, pour).
transfer(T) :- task_kind(T, transfer).
manipulate(T) :- task_kind(T, manipulate).
toolUse(T) :- task_kind(T, toolUse).
