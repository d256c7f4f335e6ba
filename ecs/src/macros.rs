//! Macros shared by the crate's modules.

/// Invokes `$m!` on every prefix of the list — `A a 0`, then `A a 0, B b 1`, and so on — so a
/// trait is implemented for every tuple arity from one line.
macro_rules! for_each_prefix {
    ($m:ident; $($t:ident $v:ident $i:tt),+) => { for_each_prefix!(@ $m; []; $($t $v $i),+); };
    (@ $m:ident; [$($done:tt)*]; $t:ident $v:ident $i:tt $(, $rt:ident $rv:ident $ri:tt)*) => {
        $m!($($done)* $t $v $i);
        for_each_prefix!(@ $m; [$($done)* $t $v $i,]; $($rt $rv $ri),*);
    };
    (@ $m:ident; [$($done:tt)*];) => {};
}
