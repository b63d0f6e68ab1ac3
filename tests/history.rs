//! A lab's episode history is bounded: past its capacity it drops the oldest records but keeps
//! numbering, so a reader asking for "everything since n" never gets a record twice.

use snakelab::lab::History;

#[test]
fn history_keeps_the_newest_records_and_counts_all() {
    let mut history = History::new(3);
    for i in 0..5 {
        history.push(i);
    }
    assert_eq!(history.total(), 5);
    assert_eq!(history.since(0).copied().collect::<Vec<_>>(), vec![2, 3, 4]);
    assert_eq!(history.since(3).copied().collect::<Vec<_>>(), vec![3, 4]);
    assert_eq!(history.since(9).count(), 0);
    history.clear();
    assert_eq!(history.total(), 0);
}
