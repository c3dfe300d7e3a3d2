<?xml version="1.0"?>
<!DOCTYPE robot [
<!ENTITY a "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa">
<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
]>
<robot name="&b;&b;&b;&b;"><link name="a"/></robot>
