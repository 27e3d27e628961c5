<!-- One <library> per module nodelet library. -->
<class_libraries>
</class_libraries>
