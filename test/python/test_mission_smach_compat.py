"""The PyPI smach works on this Python through wall_building.mission.smach_compat."""
import threading

from wall_building.mission.smach_compat import smach


class Count(smach.State):
    def __init__(self, log, name):
        smach.State.__init__(self, outcomes=['done'], output_keys=['out'])
        self.log, self.name = log, name

    def execute(self, ud):
        self.log.append(self.name)
        ud.out = self.name
        return 'done'


def test_thread_alias_behaves_like_is_alive():
    t = threading.Thread(target=lambda: None)
    assert t.isAlive() is False
    t.start()
    t.join()
    assert t.isAlive() is False


def test_concurrence_runs_its_states_and_returns_its_outcome():
    log = []
    cc = smach.Concurrence(outcomes=['ok', 'fail'], default_outcome='fail',
                           outcome_map={'ok': {'A': 'done', 'B': 'done'}})
    with cc:
        smach.Concurrence.add('A', Count(log, 'a'))
        smach.Concurrence.add('B', Count(log, 'b'))
    assert cc.execute() == 'ok'
    assert sorted(log) == ['a', 'b']


def test_state_machine_with_userdata_remapping():
    log = []
    sm = smach.StateMachine(outcomes=['end'])
    with sm:
        smach.StateMachine.add('ONE', Count(log, 'one'), transitions={'done': 'TWO'},
                               remapping={'out': 'first'})
        smach.StateMachine.add('TWO', Count(log, 'two'), transitions={'done': 'end'},
                               remapping={'out': 'second'})
    assert sm.execute() == 'end'
    assert log == ['one', 'two'] and sm.userdata.first == 'one' and sm.userdata.second == 'two'
