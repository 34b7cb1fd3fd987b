//! The CPU reference backend: a ray caster evaluating the same equations. (Stub.)
